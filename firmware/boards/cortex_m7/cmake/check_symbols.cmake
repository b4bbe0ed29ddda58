# cmake -DNM=arm-none-eabi-nm -DELF=image.elf -P check_symbols.cmake
# Fails when the image links heap, exception or RTTI support: malloc & co, operator new/delete,
# __cxa_* exception entry points, the C++ personality routine, the unwinder, typeinfo objects.
execute_process(COMMAND ${NM} ${ELF} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} ${ELF} failed (${rc})")
endif()
set(forbidden
  "^_?(malloc|free|calloc|realloc|memalign|posix_memalign|aligned_alloc|valloc|pvalloc)$"
  "^_(malloc|free|calloc|realloc|memalign)_r$"
  "^_Zn[wa]"                        # operator new, new[]
  "^_Zd[la]"                        # operator delete, delete[]
  "^__cxa_(allocate|free)_exception$" "^__cxa_.*exception" "^__cxa_(throw|rethrow|begin_catch|end_catch)$"
  "^__gxx_personality"
  "^_Unwind_"
  "^_ZTI" "^_ZTS"                   # typeinfo, typeinfo name (RTTI)
)
string(REPLACE "\n" ";" lines "${syms}")
set(found "")
foreach(line IN LISTS lines)
  string(REGEX REPLACE "^.* " "" name "${line}")
  foreach(re IN LISTS forbidden)
    if(name MATCHES "${re}")
      list(APPEND found "${name}")
      break()
    endif()
  endforeach()
endforeach()
if(found)
  list(REMOVE_DUPLICATES found)
  list(JOIN found "\n  " found_text)
  message(FATAL_ERROR "${ELF} links forbidden heap/exception/RTTI symbols:\n  ${found_text}")
endif()
message(STATUS "${ELF}: no heap, exception or RTTI symbols")
