# mpi: base::Comm over OpenMPI (Debian libopenmpi-dev); only tools/ links it
find_package(MPI REQUIRED COMPONENTS C)
file(GLOB HERD_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(herd_mpi STATIC ${HERD_MPI_SOURCES})
target_include_directories(herd_mpi PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(herd_mpi PUBLIC herd_base MPI::MPI_C Threads::Threads)
# the C API only: mpi.h in a C++ file would pull OpenMPI's retired C++ bindings (libmpi_cxx)
target_compile_definitions(herd_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
