# phase::ode, the solver side: steppers, drivers, linear algebra. Knows only X, t and f.
phase_library(ode)
target_link_libraries(phase_ode PUBLIC Eigen3::Eigen)
# The thread pool (threads.hpp): OpenMP, from the compiler (GCC's libgomp). Without it (clang
# with no libomp, as in the fuzz build), every loop runs on the calling thread.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(phase_ode PRIVATE OpenMP::OpenMP_CXX)
  # Only threads.cpp shares work out; Eigen must not start its own OpenMP loops in our sources.
  target_compile_definitions(phase_ode PRIVATE EIGEN_DONT_PARALLELIZE)
endif()
set(PHASE_HAVE_OPENMP ${OpenMP_CXX_FOUND} PARENT_SCOPE)
