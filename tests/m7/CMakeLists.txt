# Firmware tests that run on the emulated Cortex-M7 (QEMU mps2-an500); built by the m7 preset only,
# through firmware/boards/cortex_m7 (the host build's tests/ glob also finds this folder: nothing here).
if(NOT NNFC_FIRMWARE_ONLY)
  return()
endif()

# Board self-test: startup (.data, .bss, constructors), FPU, console formatting, the clock.
nnfc_m7_executable(m7_selftest SOURCES selftest.cpp QEMU_TEST)
# The same checks with one made to fail: the image must exit with status 1 (a failing check fails).
nnfc_m7_executable(m7_selftest_failing SOURCES selftest.cpp DEFINES NNFC_M7_INJECT_FAILURE QEMU_TEST EXPECT_STATUS 1)
# A fault is reported and ends the run with status 3 instead of hanging QEMU.
nnfc_m7_executable(m7_fault SOURCES fault.cpp QEMU_TEST EXPECT_STATUS 3)
# The link check must reject an image that uses the heap, operator new and exceptions' typeinfo.
nnfc_m7_executable(m7_links_heap SOURCES links_heap.cpp NO_LINK_CHECK)
nnfc_m7_link_check(m7_links_heap EXPECT_FAILURE)

# The M7 FULLY_CONNECTED kernel against a reference, every remainder and clamp.
nnfc_m7_executable(m7_fc_kernel_test SOURCES fc_kernel_test.cpp ${PROJECT_SOURCE_DIR}/firmware/nn/kernels_m7.cpp QEMU_TEST TIMEOUT 120)
