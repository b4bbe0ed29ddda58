# Fixture: firmware CMake that pulls in a host folder, and reads files under host folders (a generator's
# input in tests/, from the top or by climbing out of firmware/).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/m7 ${CMAKE_BINARY_DIR}/tests/m7)
set(REGISTRY ${PROJECT_SOURCE_DIR}/tests/oracles/node_modules)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/../../../sim/robot_config.h _config)
# A comment naming ${PROJECT_SOURCE_DIR}/tests/oracles is no use of it.
