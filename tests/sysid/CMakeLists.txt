nnfc_gtest(sysid_tests SOURCES test_sysid.cpp
           TESTDATA_SOURCES test_sysid_px4.cpp  # PX4's logs in ../shared/testdata/ulog
           LIBS nnfc_sysid nnfc_sitl)
target_compile_options(sysid_tests PRIVATE $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=vptr>)
