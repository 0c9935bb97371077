# lass_core: the simulation library. Eigen only: no I/O, no JSON, no server code.
file(GLOB LASS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lass_core STATIC ${LASS_CORE_SOURCES})
target_include_directories(lass_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lass_core PUBLIC Eigen3::Eigen)
# GCC only: the fuzz build's clang would need its own LTO linker plugin.
if(LASS_CORE_LTO AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT lass_ipo_ok OUTPUT lass_ipo_error)
  if(lass_ipo_ok)
    set_property(TARGET lass_core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(WARNING "LASS_CORE_LTO: no link-time optimisation here: ${lass_ipo_error}")
  endif()
endif()
# The simulation never reads errno nor traps on floating-point exceptions: sqrt becomes one
# instruction. Values do not change (no contraction, reassociation or fast-math; the reference
# outputs are bit-identical).
target_compile_options(lass_core PRIVATE -fno-math-errno -fno-trapping-math)
