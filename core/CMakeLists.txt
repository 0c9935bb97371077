# lass_core: the simulation library. Eigen only: no I/O, no JSON, no server code.
file(GLOB LASS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lass_core STATIC ${LASS_CORE_SOURCES})
target_include_directories(lass_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(lass_core PUBLIC Eigen3::Eigen)
if(LASS_CORE_LTO)
  set_property(TARGET lass_core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
endif()
# The simulation never reads errno nor traps on floating-point exceptions: sqrt becomes one
# instruction. Values do not change (no contraction, reassociation or fast-math; the reference
# outputs are bit-identical).
target_compile_options(lass_core PRIVATE -fno-math-errno -fno-trapping-math)
