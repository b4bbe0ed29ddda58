# Functions for Cortex-M7 images (included by the top-level CMakeLists.txt in the m7 build).
#
# nnfc_m7_executable(<name> SOURCES ... [LIBS ...] [BOARD qemu|stm32h743] [STACK_SIZE bytes]
#                    [QEMU_TEST] [EXPECT_STATUS n] [TIMEOUT s] [NO_LINK_CHECK])
#   Builds <name>.elf with the board's startup, console and clock, its linker script and a map file
#   (<name>.map). QEMU_TEST adds the CTest test m7.<name>: the image runs under QEMU (killed after
#   TIMEOUT s, default 60) and passes when it exits with EXPECT_STATUS (default 0). Unless
#   NO_LINK_CHECK, the test m7.<name>.link_check fails if heap/exception/RTTI symbols are linked.
#
# nnfc_m7_embed_file(<target> <file> <symbol>)
#   Compiles <file>'s bytes into <target> as `extern "C" alignas(16) const unsigned char symbol[]` and
#   `const unsigned int symbol_len`, generated in the build directory at build time.
set(NNFC_M7_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR}/..)
# The images link with the C driver (see below), which does not add libm itself: put it at the very end
# of every link line, after all libraries that may need it.
set(CMAKE_C_STANDARD_LIBRARIES "-lm")

function(nnfc_m7_executable name)
  cmake_parse_arguments(E "QEMU_TEST;NO_LINK_CHECK" "BOARD;EXPECT_STATUS;TIMEOUT;STACK_SIZE" "SOURCES;LIBS;DEFINES" ${ARGN})
  if(NOT E_BOARD)
    set(E_BOARD qemu)
  endif()
  if(E_BOARD STREQUAL "qemu")
    set(script mps2_an500.ld)
  elseif(E_BOARD STREQUAL "stm32h743")
    set(script stm32h743.ld)
  else()
    message(FATAL_ERROR "nnfc_m7_executable(${name}): unknown BOARD ${E_BOARD}")
  endif()
  if(NOT DEFINED E_EXPECT_STATUS)
    set(E_EXPECT_STATUS 0)
  endif()
  if(NOT E_TIMEOUT)
    set(E_TIMEOUT 60)
  endif()
  add_executable(${name} ${E_SOURCES})
  nnfc_firmware_target(${name})
  # Linked by the C driver: no libstdc++/libsupc++ at all (the firmware needs none of it, and Debian's
  # libstdc++-arm-none-eabi-dev has headers only); libm through CMAKE_C_STANDARD_LIBRARIES.
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINKER_LANGUAGE C)
  target_link_libraries(${name} PRIVATE nnfc_m7_board ${E_LIBS})
  target_compile_definitions(${name} PRIVATE ${E_DEFINES})
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs
    -L${NNFC_M7_BOARD_DIR}/ld -T${script}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map -Wl,--cref)
  if(E_STACK_SIZE)
    target_link_options(${name} PRIVATE -Wl,--defsym=NNFC_STACK_SIZE=${E_STACK_SIZE})
  endif()
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
    ${NNFC_M7_BOARD_DIR}/ld/${script} ${NNFC_M7_BOARD_DIR}/ld/sections.ld)
  if(E_QEMU_TEST)
    add_test(NAME m7.${name}
      COMMAND ${NNFC_M7_BOARD_DIR}/cmake/run_qemu.sh ${E_TIMEOUT} ${E_EXPECT_STATUS} $<TARGET_FILE:${name}>)
    set_tests_properties(m7.${name} PROPERTIES TIMEOUT ${E_TIMEOUT})
  endif()
  if(NOT E_NO_LINK_CHECK)
    nnfc_m7_link_check(${name})
  endif()
endfunction()

# The link check as a test of its own (also used to prove the check fails on a bad image).
function(nnfc_m7_link_check name)
  cmake_parse_arguments(L "EXPECT_FAILURE" "" "" ${ARGN})
  add_test(NAME m7.${name}.link_check
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:${name}>
            -P ${NNFC_M7_BOARD_DIR}/cmake/check_symbols.cmake)
  if(L_EXPECT_FAILURE)
    # Passes only on the checker's own verdict, not on any other failure (nm missing, bad path).
    set_tests_properties(m7.${name}.link_check PROPERTIES PASS_REGULAR_EXPRESSION "links forbidden")
  endif()
endfunction()

function(nnfc_m7_embed_file target file symbol)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded/${symbol}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/embedded
    COMMAND ${CMAKE_COMMAND} -DINPUT=${file} -DOUTPUT=${out} -DNAME=${symbol}
            -P ${NNFC_M7_BOARD_DIR}/cmake/embed_file.cmake
    DEPENDS ${file} ${NNFC_M7_BOARD_DIR}/cmake/embed_file.cmake
    COMMENT "Embedding ${file} as ${symbol}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
endfunction()
