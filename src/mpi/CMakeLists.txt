# phase::mpi: the Reduction of phase::ode over MPI_COMM_WORLD, and a particle scene split among
# ranks by space (ghosts, migration, gathering). Built only when CMake finds MPI.
phase_library(mpi)
target_link_libraries(phase_mpi PUBLIC phase_scene MPI::MPI_CXX)
