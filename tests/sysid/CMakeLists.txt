nnfc_gtest(sysid_tests SOURCES sysid_test.cpp
           TESTDATA_SOURCES sysid_px4_test.cpp  # PX4's logs in ../shared/testdata/ulog
           LIBS nnfc_sysid nnfc_sitl)
target_compile_options(sysid_tests PRIVATE $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=vptr>)
