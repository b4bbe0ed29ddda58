nnfc_gtest(test_plot SOURCES plot_test.cpp LIBS nnfc_plot nnfc_test_sample_flight)
target_include_directories(test_plot PRIVATE ${PROJECT_SOURCE_DIR}/tests/ulog)

# The command line: two flight logs (the ULog oracle's, written by the writer and by the logger module)
# overlaid into one figure.
add_test(NAME nnfc_plot_two_logs
         COMMAND nnfc plot ${CMAKE_BINARY_DIR}/tests/ulog/oracle/flight.ulg ${CMAKE_BINARY_DIR}/tests/ulog/oracle/logger.ulg
                 --labels writer,logger --out ${CMAKE_CURRENT_BINARY_DIR}/two_logs.png)
set_tests_properties(nnfc_plot_two_logs PROPERTIES FIXTURES_REQUIRED ulog_oracle PASS_REGULAR_EXPRESSION "wrote .*two_logs.png")
add_test(NAME nnfc_plot_bad_log COMMAND nnfc plot ${PROJECT_SOURCE_DIR}/README.md --out ${CMAKE_CURRENT_BINARY_DIR}/bad.png)
set_tests_properties(nnfc_plot_bad_log PROPERTIES PASS_REGULAR_EXPRESSION "README.md: offset 0: not a ULog file")
# The same as SVG and PDF; a figure name with another extension is refused before any log is read.
add_test(NAME nnfc_plot_two_logs_svg
         COMMAND nnfc plot ${CMAKE_BINARY_DIR}/tests/ulog/oracle/flight.ulg --out ${CMAKE_CURRENT_BINARY_DIR}/two_logs.svg)
set_tests_properties(nnfc_plot_two_logs_svg PROPERTIES FIXTURES_REQUIRED ulog_oracle PASS_REGULAR_EXPRESSION "wrote .*two_logs.svg")
add_test(NAME nnfc_plot_two_logs_pdf
         COMMAND nnfc plot ${CMAKE_BINARY_DIR}/tests/ulog/oracle/flight.ulg --out ${CMAKE_CURRENT_BINARY_DIR}/two_logs.pdf)
set_tests_properties(nnfc_plot_two_logs_pdf PROPERTIES FIXTURES_REQUIRED ulog_oracle PASS_REGULAR_EXPRESSION "wrote .*two_logs.pdf")
add_test(NAME nnfc_plot_unknown_format COMMAND nnfc plot ${PROJECT_SOURCE_DIR}/README.md --out fig.bmp)
set_tests_properties(nnfc_plot_unknown_format PROPERTIES WILL_FAIL ON)
add_test(NAME nnfc_plot_unknown_format_message COMMAND nnfc plot ${PROJECT_SOURCE_DIR}/README.md --out fig.bmp)
set_tests_properties(nnfc_plot_unknown_format_message PROPERTIES PASS_REGULAR_EXPRESSION "fig.bmp: unknown figure format '.bmp' \\(use .png, .svg or .pdf\\)")
