nnfc_gtest(metrics_test SOURCES actuation_test.cpp LIBS nnfc_metrics)
