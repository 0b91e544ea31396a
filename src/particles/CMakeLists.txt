# phase::particles, the particle side: particle systems, forces, colliders, emitters. A particle
# system is one kind of OdeSystem, so it links the solver side's interfaces, never the reverse.
phase_library(particles)
target_link_libraries(phase_particles PUBLIC phase_ode)
