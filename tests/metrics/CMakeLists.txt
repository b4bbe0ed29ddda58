nnfc_gtest(metrics_test SOURCES test_actuation.cpp LIBS nnfc_metrics)
