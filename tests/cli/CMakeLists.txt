# The `nnfc` command line with bad input: each error names the option or file, exits 1 and writes
# nothing; failed flights exit 2 (3: a failsafe took over); JSON figures that do not exist are null;
# progress off a terminal is one line per evaluation, never a redrawn bar.
add_test(NAME nnfc_cli_errors COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors_test.sh $<TARGET_FILE:nnfc> ${PROJECT_SOURCE_DIR})
set_tests_properties(nnfc_cli_errors PROPERTIES PASS_REGULAR_EXPRESSION "cli_errors_test: ok" TIMEOUT 300)
add_test(NAME nnfc_cli_flight_status COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_flight_status_test.sh $<TARGET_FILE:nnfc> ${PROJECT_SOURCE_DIR})
set_tests_properties(nnfc_cli_flight_status PROPERTIES PASS_REGULAR_EXPRESSION "cli_flight_status_test: ok" TIMEOUT 300)
# `nnfc sitl -o BASE` / `--ulog FILE` (only in a build with the MAVLink link, as the command itself).
if(TARGET nnfc_mavlink_udp)
  add_test(NAME nnfc_sitl_out COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sitl_out_test.sh $<TARGET_FILE:nnfc>)
  set_tests_properties(nnfc_sitl_out PROPERTIES PASS_REGULAR_EXPRESSION "sitl_out_test: ok" TIMEOUT 120)
endif()
