# build/lass: the command-line entry point (atmosphere, vehicle, ...).
file(GLOB LASS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(lass ${LASS_CLI_SOURCES})
target_link_libraries(lass PRIVATE lass_api lass_server CLI11::CLI11)
# `lass montecarlo --mpi` (cli/mpi_shards.h): Open MPI when present (scripts/setup installs it),
# not in a sanitizer build (Open MPI's own allocations are not ours to answer for there; the
# MPI test runs in the normal build).
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND AND NOT LASS_SANITIZE)
  target_link_libraries(lass PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lass PRIVATE LASS_HAVE_MPI)
endif()
set_target_properties(lass PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
