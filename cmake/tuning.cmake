# The processor the code is scheduled for (docs/performance.md, eighth round). -mtune chooses
# among instructions of the same instruction set and orders them for that processor's pipeline;
# it never changes the instruction set (the binary runs on any x86-64) nor a floating-point
# operation (no FMA, no reassociation), so the results are the untuned build's to the last bit
# (the reference outputs are identical). It took 5-8 % off the minor cycle on this machine's AMD
# EPYC. LASS_TUNE= (empty) keeps the compiler's default, generic.
set(LASS_TUNE "native" CACHE STRING "Processor to tune for, -mtune=... (empty: the compiler's default)")
if(LASS_TUNE)
  include(CheckCXXCompilerFlag)
  string(MAKE_C_IDENTIFIER "lass_tune_${LASS_TUNE}_ok" lass_tune_check)
  check_cxx_compiler_flag("-mtune=${LASS_TUNE}" ${lass_tune_check})
  if(${lass_tune_check})
    add_compile_options(-mtune=${LASS_TUNE})
    add_link_options(-mtune=${LASS_TUNE})  # lass_core's LTO code is generated at the link
  else()
    message(WARNING "LASS_TUNE: the compiler does not take -mtune=${LASS_TUNE}; not tuned")
  endif()
endif()
