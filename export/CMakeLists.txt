# export/: network description -> .tflite (float32, int8 post-training quantization) -> C array; the
# weights file `nnfc export` reads; reading metadata and dense networks back from any .tflite.
find_program(NNFC_FLATC flatc REQUIRED)   # Debian flatbuffers-compiler (scripts/setup.sh)
set(NNFC_EXPORT_SCHEMA ${CMAKE_CURRENT_SOURCE_DIR}/tflite_subset.fbs)
set(NNFC_EXPORT_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated/tflite_subset_generated.h)
add_custom_command(
  OUTPUT ${NNFC_EXPORT_GENERATED}
  COMMAND ${NNFC_FLATC} --cpp -o ${CMAKE_CURRENT_BINARY_DIR}/generated ${NNFC_EXPORT_SCHEMA}
  DEPENDS ${NNFC_EXPORT_SCHEMA}
  COMMENT "flatc: export/tflite_subset.fbs"
  VERBATIM)

add_library(nnfc_export STATIC
  c_array.cpp
  network.cpp
  policy_spec.cpp
  px4_export.cpp
  quantize.cpp
  tflite_file.cpp
  tflite_reader.cpp
  tflite_writer.cpp
  weights_file.cpp
  ${NNFC_EXPORT_GENERATED})
target_include_directories(nnfc_export PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(nnfc_export PUBLIC nnfc_nn PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
