nnfc_gtest(test_ulog SOURCES test_ulog_writer.cpp LIBS nnfc_ulog)
