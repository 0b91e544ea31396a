#pragma once
// What each source file of the module registers; module.cpp calls them in order.
#include <pybind11/pybind11.h>

namespace phase::python {

void bindMethods(pybind11::module_& m);    // methods.cpp: the registry
void bindOdeSystem(pybind11::module_& m);  // ode_system.cpp: OdeSystem subclasses, integrate
void bindSolveIvp(pybind11::module_& m);   // solve_ivp.cpp: the core of phase.solve_ivp
void bindScene(pybind11::module_& m);      // scene.cpp: scenes, run in C++
void bindParticles(pybind11::module_& m);  // particles.cpp: phase.ParticleSystem

}  // namespace phase::python
