# An outside project that uses an installed phase, as the README shows.
cmake_minimum_required(VERSION 3.25)
project(phase_consumer LANGUAGES CXX)
find_package(phase CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE phase::phase)

# The solver side alone: links phase::ode, nothing of particles or scenes.
add_executable(consumer_ode ode_main.cpp)
target_link_libraries(consumer_ode PRIVATE phase::ode)

# phase::mpi, where phase was built with MPI: sums over the ranks with the solver side's
# Reduction (run under mpirun by check.sh).
if(TARGET phase::mpi)
  add_executable(consumer_mpi mpi_main.cpp)
  target_link_libraries(consumer_mpi PRIVATE phase::mpi)
endif()
