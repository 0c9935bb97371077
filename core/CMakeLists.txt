# lass_core: the simulation library. Eigen only: no I/O, no JSON, no server code.
file(GLOB LASS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lass_core STATIC ${LASS_CORE_SOURCES})
target_include_directories(lass_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lass_core PUBLIC Eigen3::Eigen)
# Link-time optimisation (docs/performance.md, fourth and eleventh rounds). GCC's own; with
# Clang, full (not CMake's default thin) LTO of the library's bitcode, which every executable
# that links it then optimises at its link by lld (thin LTO left ~6 % of the cycle behind), with
# the inliner's threshold at 1000 (225 by default): the cycle's small functions (the Euler trig,
# the derivative, the integrator step) then inline into their one caller, ~6 % less time, the
# same results (inlining moves no floating-point operation). The fuzz build stays without: its
# instrumentation is what it measures.
if(LASS_CORE_LTO AND NOT LASS_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT lass_ipo_ok OUTPUT lass_ipo_error)
  if(NOT lass_ipo_ok)
    message(WARNING "LASS_CORE_LTO: no link-time optimisation here: ${lass_ipo_error}")
  elseif(CMAKE_CXX_COMPILER_ID MATCHES "^(GNU|Clang)$")
    # Clang: CMake's property gives llvm-ar and -flto=thin, which -flto=full (the last) overrides.
    set_property(TARGET lass_core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      target_compile_options(lass_core PRIVATE -flto=full)
      target_link_options(lass_core INTERFACE -fuse-ld=lld -flto=full
                          -Wl,-mllvm,-inline-threshold=1000)
    endif()
  endif()
endif()
# The simulation never reads errno nor traps on floating-point exceptions: sqrt becomes one
# instruction. Values do not change (no contraction, reassociation or fast-math; the reference
# outputs are bit-identical).
target_compile_options(lass_core PRIVATE -fno-math-errno -fno-trapping-math)
