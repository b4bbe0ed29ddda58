set(_neural_tests observation_test.cpp action_mapping_test.cpp policy_model_test.cpp neural_module_test.cpp
    envelope_test.cpp)
set(_neural_libs nnfc_fw_neural_control nnfc_fw_neural_default_policy nnfc_fw_modules nnfc_export nnfc_sim Eigen3::Eigen)
if(TARGET nnfc_sitl AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/neural_sitl_test.cpp)
  list(APPEND _neural_tests neural_sitl_test.cpp envelope_sitl_test.cpp position_loss_sitl_test.cpp)
  list(APPEND _neural_libs nnfc_neural_sitl nnfc_sitl)
endif()
nnfc_gtest(neural_test SOURCES ${_neural_tests} LIBS ${_neural_libs}
           TESTDATA_TESTS NeuralPolicyModel.Px4X500PolicyFitsWithDefaultSpec NeuralPolicyModel.WrongShapesRefusedWithNumbers
                          NeuralPolicyModel.QuantizedIoRefused NeuralModule.Px4X500Policy* NeuralSitl.AerialGymX500PolicyFliesTheSquare)
target_include_directories(neural_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests that fly PX4's Aerial Gym policy from the shared test data: only where it exists.
if(EXISTS ${NNFC_TESTDATA}/tflite/px4_x500_e2e_15088.tflite)
  target_compile_definitions(neural_test PRIVATE NNFC_HAVE_PX4_POLICY=1)
endif()
