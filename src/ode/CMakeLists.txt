# phase::ode, the solver side: steppers, drivers, linear algebra. Knows only X, t and f.
phase_library(ode)
target_link_libraries(phase_ode PUBLIC Eigen3::Eigen)
# The thread pool (threads.cpp): std::thread workers of our own (see docs/architecture.md for
# why not OpenMP). Eigen must not start OpenMP loops of its own in our sources either.
find_package(Threads REQUIRED)
target_link_libraries(phase_ode PUBLIC Threads::Threads)
target_compile_definitions(phase_ode PRIVATE EIGEN_DONT_PARALLELIZE)
