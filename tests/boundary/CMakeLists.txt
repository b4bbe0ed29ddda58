# The firmware boundary as a test: no file under firmware/ includes host code, and no firmware CMake names a
# path into a host folder (check_firmware_includes.cmake).
add_test(NAME firmware_boundary
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/firmware -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_includes.cmake)
set_tests_properties(firmware_boundary PROPERTIES PASS_REGULAR_EXPRESSION "firmware boundary: ok")
# The check fails on a tree that crosses the boundary (bad_firmware/), naming each file and line (and not the
# comment line there).
add_test(NAME firmware_boundary_catches_host_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/bad_firmware -P ${CMAKE_CURRENT_SOURCE_DIR}/check_firmware_includes.cmake)
set_tests_properties(firmware_boundary_catches_host_include PROPERTIES PASS_REGULAR_EXPRESSION
  "example/CMakeLists.txt:3: names a host folder.*example/CMakeLists.txt:4: names a host folder.*example/CMakeLists.txt:5: names a host folder.*example/example.cpp:3: includes host code.*example/example.cpp:4: includes host code.*firmware boundary: 5 reference")
