nnfc_gtest(test_plot SOURCES test_plot.cpp LIBS nnfc_plot nnfc_test_sample_flight)
target_include_directories(test_plot PRIVATE ${PROJECT_SOURCE_DIR}/tests/ulog)
