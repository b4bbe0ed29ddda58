# Firmware code obeys the freestanding rules on every build, host included, so that a violation
# (exceptions, RTTI) fails on the developer's machine and not only in the cross build.
# -ffp-contract=off: no a*b+c fused into one multiply-add. The Cortex-M7 has VFMA and GCC fuses by
# default; the x86-64 host build has no FMA instruction, so the SITL board rounds every product. With it
# the HITL image's estimator and the neural module's observations were 1-10 ulps off its SITL twin's on
# nearly every step; off everywhere, they are the same bit for bit (an int8 policy quantizes what they
# feed, and one rounding step there can be a whole quantum). The host's arithmetic does not change.
# Fused multiply-adds stay where the code asks for them (fmaf, kernels_m7.cpp's VFMA).
function(nnfc_firmware_target target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    return()
  endif()
  set_target_properties(${target} PROPERTIES CXX_STANDARD 17)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics> -ffp-contract=off)
endfunction()
