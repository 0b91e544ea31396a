# phase::ode, the solver side: steppers, drivers, linear algebra. Knows only X, t and f.
phase_library(ode)
target_link_libraries(phase_ode PUBLIC Eigen3::Eigen)
