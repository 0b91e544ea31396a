// The compiled half of the Python package `phase` (phase/_phase*.so); phase/__init__.py
// re-exports it and adds solve_ivp's argument handling and result class.
#include "bindings.hpp"

PYBIND11_MODULE(_phase, m) {
  m.doc() = "phase: ODE steppers and drivers in C++, right-hand sides in Python";
  phase::python::bindMethods(m);
  phase::python::bindOdeSystem(m);
  phase::python::bindSolveIvp(m);
  phase::python::bindScene(m);
  phase::python::bindParticles(m);
}
