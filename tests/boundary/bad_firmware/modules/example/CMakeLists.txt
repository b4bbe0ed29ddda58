# Fixture: firmware CMake that pulls in a host folder.
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/m7 ${CMAKE_BINARY_DIR}/tests/m7)
