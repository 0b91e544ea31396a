// Built by the test ode_cannot_include_particles against phase::ode alone: it must fail to
// compile, because the solver side's include path has no particle headers.
#include <phase/ode/stepper.hpp>
#include <phase/particles/particle_system.hpp>

int layeringProbe() {
  return 0;
}
