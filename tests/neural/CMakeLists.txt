set(_neural_tests test_observation.cpp test_action_mapping.cpp test_policy_model.cpp test_neural_module.cpp)
set(_neural_libs nnfc_fw_neural_control nnfc_fw_neural_default_policy nnfc_fw_modules nnfc_export nnfc_sim Eigen3::Eigen)
if(TARGET nnfc_sitl AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_neural_sitl.cpp)
  list(APPEND _neural_tests test_neural_sitl.cpp)
  list(APPEND _neural_libs nnfc_neural_sitl nnfc_sitl)
endif()
nnfc_gtest(neural_test SOURCES ${_neural_tests} LIBS ${_neural_libs}
           TESTDATA_TESTS NeuralPolicyModel.Px4X500PolicyFitsWithDefaultSpec NeuralPolicyModel.WrongShapesRefusedWithNumbers
                          NeuralPolicyModel.QuantizedIoRefused NeuralModule.Px4X500Policy* NeuralSitl.AerialGymX500PolicyFliesTheSquare)
target_include_directories(neural_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
