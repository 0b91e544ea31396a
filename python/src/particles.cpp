// phase.ParticleSystem from Python: particles (mass, position, velocity, fixed), the forces of
// include/phase/particles/forces (gravity, viscous drag, springs, anchor springs) and the plane
// and sphere colliders. It is a phase.OdeSystem implemented in C++, so phase.integrate runs it
// with no Python in the loop and the GIL released. phase/_particles.py adds the keyword checks
// and the friendly names over the primitives registered here (names starting with "_").
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "particles.hpp"
#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "python_rhs.hpp"

namespace py = pybind11;

namespace phase::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shapeOf(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    s += std::to_string(a.shape(i)) + (a.ndim() == 1 ? "," : i + 1 < a.ndim() ? ", " : "");
  return s + ")";
}

/// value as float64 (TypeError for complex or non-numeric values, naming `what`).
Doubles doubles(const py::handle& value, const std::string& what) {
  py::array a = py::array::ensure(value);
  if (!a || a.dtype().kind() == 'c' || a.dtype().kind() == 'O' || a.dtype().kind() == 'U' ||
      a.dtype().kind() == 'S') {
    throw py::type_error(what + " must hold real numbers");
  }
  return Doubles::ensure(a);
}

void requireFinite(const double* data, std::size_t n, const std::string& what) {
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(data[k])) {
      throw py::value_error(what + " must be finite: it holds " + std::to_string(data[k]) +
                            " at index " + std::to_string(k));
    }
  }
}

Vec3 vec3(const py::handle& value, const std::string& what) {
  Doubles a = doubles(value, what);
  if (a.ndim() != 1 || a.size() != 3) {
    throw py::value_error(what + " has shape " + shapeOf(a) + ", expected (3,)");
  }
  requireFinite(a.data(), 3, what);
  return {a.data()[0], a.data()[1], a.data()[2]};
}

/// An (N, 3) array (one row per particle), or a single row broadcast to N rows.
std::vector<double> rows3(const py::handle& value, std::size_t n, const std::string& what) {
  Doubles a = doubles(value, what);
  std::vector<double> out(3 * n);
  if (a.ndim() == 1 && a.size() == 3) {
    for (std::size_t i = 0; i < n; ++i)
      std::copy(a.data(), a.data() + 3, out.begin() + static_cast<std::ptrdiff_t>(3 * i));
  } else if (a.ndim() == 2 && static_cast<std::size_t>(a.shape(0)) == n && a.shape(1) == 3) {
    std::copy(a.data(), a.data() + 3 * n, out.begin());
  } else {
    throw py::value_error(what + " has shape " + shapeOf(a) + ", expected (" + std::to_string(n) +
                          ", 3) or (3,)");
  }
  requireFinite(out.data(), out.size(), what);
  return out;
}

/// A length-n vector, or a scalar broadcast to n.
std::vector<double> column(const py::handle& value, std::size_t n, const std::string& what) {
  Doubles a = doubles(value, what);
  std::vector<double> out(n);
  if (a.ndim() == 0 || (a.ndim() == 1 && a.size() == 1 && n != 1)) {
    std::fill(out.begin(), out.end(), a.data()[0]);
  } else if (a.ndim() == 1 && static_cast<std::size_t>(a.size()) == n) {
    std::copy(a.data(), a.data() + n, out.begin());
  } else {
    throw py::value_error(what + " has shape " + shapeOf(a) + ", expected (" + std::to_string(n) +
                          ",) or a scalar");
  }
  requireFinite(out.data(), out.size(), what);
  return out;
}

std::size_t particleIndex(const PythonParticles& s, py::ssize_t i, const std::string& what) {
  if (i < 0 || static_cast<std::size_t>(i) >= s.particleCount()) {
    throw py::index_error(what + " " + std::to_string(i) + " is not a particle (the system has " +
                          std::to_string(s.particleCount()) + ")");
  }
  return static_cast<std::size_t>(i);
}

/// A state of the system's dimension: `x` when given (checked), else the current state.
std::vector<double> stateOr(const PythonParticles& s, const py::object& x,
                            const std::string& what) {
  std::vector<double> out(s.dimension());
  if (x.is_none()) {
    s.getState(out);
    return out;
  }
  Doubles a = doubles(x, what);
  if (a.ndim() != 1 || static_cast<std::size_t>(a.size()) != s.dimension()) {
    throw py::value_error(what + " has shape " + shapeOf(a) + ", expected (" +
                          std::to_string(s.dimension()) + ",): 6 numbers per particle, [x1, v1, " +
                          "x2, v2, ...]");
  }
  std::copy(a.data(), a.data() + out.size(), out.begin());
  requireFinite(out.data(), out.size(), what);
  return out;
}

py::array_t<double> perParticle(const PythonParticles& s, std::size_t offset) {
  const auto n = static_cast<py::ssize_t>(s.particleCount());
  py::array_t<double> a({n, static_cast<py::ssize_t>(3)});
  const std::span<const double> X = s.state();
  double* out = a.mutable_data();
  for (std::size_t i = 0; i < s.particleCount(); ++i) {
    for (std::size_t k = 0; k < 3; ++k)
      out[3 * i + k] = X[kParticleStride * i + offset + k];
  }
  return a;
}

ContactMaterial material(double restitution, double friction) {
  if (!(restitution >= 0 && restitution <= 1)) {
    throw py::value_error("restitution must be in [0, 1], got " + std::to_string(restitution));
  }
  if (!(friction >= 0) || !std::isfinite(friction)) {
    throw py::value_error("friction must be >= 0 and finite, got " + std::to_string(friction));
  }
  return {restitution, friction};
}

}  // namespace

void bindParticles(py::module_& m) {
  py::class_<PythonParticles, OdeSystem>(
      m, "_ParticleSystem",
      "The C++ phase::ParticleSystem (state [x1, v1, x2, v2, ...]); use phase.ParticleSystem.")
      .def(py::init<>())
      .def(
          "_add_particles",
          [](PythonParticles& s, const py::object& positions, const py::object& velocities,
             const py::object& masses, const py::object& fixed, std::size_t count) {
            const std::vector<double> x = rows3(positions, count, "position");
            const std::vector<double> v = rows3(velocities, count, "velocity");
            const std::vector<double> mass = column(masses, count, "mass");
            const std::vector<double> pin = column(fixed, count, "fixed");
            for (std::size_t i = 0; i < count; ++i) {
              if (!(mass[i] > 0)) {
                throw py::value_error("mass must be positive, got " + std::to_string(mass[i]) +
                                      (count > 1 ? " for particle " + std::to_string(i) : ""));
              }
            }
            const std::size_t first = s.particleCount();
            for (std::size_t i = 0; i < count; ++i) {
              Particle p;
              p.position = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
              p.velocity = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
              p.mass = mass[i];
              p.pinned = pin[i] != 0;
              s.addParticle(p);
            }
            return first;
          },
          py::arg("positions"), py::arg("velocities"), py::arg("masses"), py::arg("fixed"),
          py::arg("count"))
      .def_property_readonly("particle_count", &PythonParticles::particleCount)
      .def_property_readonly("dimension", &PythonParticles::dimension)
      .def_property_readonly(
          "positions", [](const PythonParticles& s) { return perParticle(s, 0); },
          "A copy of the positions, one row per particle (N, 3).")
      .def_property_readonly(
          "velocities", [](const PythonParticles& s) { return perParticle(s, 3); },
          "A copy of the velocities, one row per particle (N, 3).")
      .def_property_readonly("masses",
                             [](const PythonParticles& s) {
                               return py::array_t<double>(
                                   static_cast<py::ssize_t>(s.particleCount()), s.masses().data());
                             })
      .def_property_readonly("fixed",
                             [](const PythonParticles& s) {
                               py::array_t<bool> a(static_cast<py::ssize_t>(s.particleCount()));
                               for (std::size_t i = 0; i < s.particleCount(); ++i)
                                 a.mutable_data()[i] = s.pinned(i);
                               return a;
                             })
      .def(
          "set_fixed",
          [](PythonParticles& s, py::ssize_t i, bool fixed) {
            s.setPinned(particleIndex(s, i, "set_fixed: index"), fixed);
          },
          py::arg("i"), py::arg("fixed") = true)
      .def(
          "set_position",
          [](PythonParticles& s, py::ssize_t i, const py::object& p) {
            s.setPosition(particleIndex(s, i, "set_position: index"), vec3(p, "position"));
          },
          py::arg("i"), py::arg("position"))
      .def(
          "set_velocity",
          [](PythonParticles& s, py::ssize_t i, const py::object& v) {
            s.setVelocity(particleIndex(s, i, "set_velocity: index"), vec3(v, "velocity"));
          },
          py::arg("i"), py::arg("velocity"))
      .def(
          "set_state",
          [](PythonParticles& s, const py::object& x) { s.setState(stateOr(s, x, "state")); },
          py::arg("x"), "Replaces the state ([x1, v1, x2, v2, ...], 6 numbers per particle).")
      .def(
          "derivatives",
          [](const PythonParticles& s, const py::object& x, double t) {
            const std::vector<double> X = stateOr(s, x, "x");
            std::vector<double> dXdt(X.size());
            s.evaluateDerivatives(X, t, dXdt);
            return copyToArray(dXdt);
          },
          py::arg("x") = py::none(), py::arg("t") = 0.0,
          "f(x, t) = [v1, F1/m1, v2, F2/m2, ...] (zero for fixed particles); x: the current "
          "state when not given.")
      .def(
          "fun",
          [](const PythonParticles& s, double t, const py::object& y) {
            const std::vector<double> X = stateOr(s, y, "y");
            std::vector<double> dXdt(X.size());
            s.evaluateDerivatives(X, t, dXdt);
            return copyToArray(dXdt);
          },
          py::arg("t"), py::arg("y"),
          "f with SciPy's signature fun(t, y), for phase.solve_ivp or scipy.integrate.solve_ivp "
          "(phase.integrate runs the system without Python in the loop).")
      .def(
          "energy",
          [](const PythonParticles& s, const py::object& x) {
            const Energy e = s.energy(stateOr(s, x, "x"));
            return py::make_tuple(e.kinetic, e.potential);
          },
          py::arg("x") = py::none(),
          "(kinetic, potential) in joules of x (the current state when not given).")
      .def(
          "energies",
          [](const PythonParticles& s, const py::object& states) {
            Doubles a = doubles(states, "states");
            const std::size_t n = s.dimension();
            if (a.ndim() != 2 || static_cast<std::size_t>(a.shape(1)) != n) {
              throw py::value_error("states has shape " + shapeOf(a) + ", expected (frames, " +
                                    std::to_string(n) + ")");
            }
            const auto frames = static_cast<std::size_t>(a.shape(0));
            py::array_t<double> kinetic(static_cast<py::ssize_t>(frames));
            py::array_t<double> potential(static_cast<py::ssize_t>(frames));
            for (std::size_t k = 0; k < frames; ++k) {
              const Energy e = s.energy(std::span<const double>(a.data() + k * n, n));
              kinetic.mutable_data()[k] = e.kinetic;
              potential.mutable_data()[k] = e.potential;
            }
            return py::make_tuple(kinetic, potential);
          },
          py::arg("states"),
          "(kinetic, potential) arrays for each row of states (frames x dimension).")
      .def("forces",
           [](const PythonParticles& s) {
             std::vector<std::string> names;
             for (const auto& f : s.forces())
               names.emplace_back(f->name());
             return names;
           })
      .def("colliders",
           [](const PythonParticles& s) {
             std::vector<std::string> names;
             for (const auto& c : s.colliders.all())
               names.emplace_back(c->name());
             return names;
           })
      .def(
          "_add_gravity",
          [](PythonParticles& s, const py::object& g) {
            s.addForce(std::make_unique<Gravity>(vec3(g, "gravity: g")));
          },
          py::arg("g"))
      .def(
          "_add_drag",
          [](PythonParticles& s, double k) {
            if (!(k >= 0) || !std::isfinite(k)) {
              throw py::value_error("drag: coefficient must be >= 0 and finite, got " +
                                    std::to_string(k));
            }
            s.addForce(std::make_unique<ViscousDrag>(k));
          },
          py::arg("coefficient"))
      .def(
          "_add_springs",
          [](PythonParticles& s, const py::object& pairs, const py::object& stiffness,
             const py::object& damping, const py::object& restLength) {
            py::array_t<long long, py::array::c_style | py::array::forcecast> p =
                py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(pairs);
            if (!p || p.ndim() != 2 || p.shape(1) != 2) {
              throw py::value_error("springs: pairs must be an (M, 2) array of particle indices" +
                                    (p ? std::string(", got shape ") + shapeOf(p) : ""));
            }
            const auto count = static_cast<std::size_t>(p.shape(0));
            const std::vector<double> ks = column(stiffness, count, "springs: stiffness");
            const std::vector<double> kd = column(damping, count, "springs: damping");
            auto springs = std::make_unique<Springs>();
            for (std::size_t k = 0; k < count; ++k) {
              const std::size_t i = particleIndex(s, p.data()[2 * k], "springs: end");
              const std::size_t j = particleIndex(s, p.data()[2 * k + 1], "springs: end");
              double rest = 0;
              if (restLength.is_none()) {
                rest = (s.particle(i).position - s.particle(j).position).norm();
              } else {
                rest = column(restLength, count, "springs: rest_length")[k];
              }
              Spring spring;
              spring.i = static_cast<std::uint32_t>(i);
              spring.j = static_cast<std::uint32_t>(j);
              spring.stiffness = ks[k];
              spring.damping = kd[k];
              spring.restLength = rest;
              springs->add(spring);  // std::invalid_argument (ValueError) for i == j, k_s <= 0
            }
            s.addForce(std::move(springs));
          },
          py::arg("pairs"), py::arg("stiffness"), py::arg("damping"), py::arg("rest_length"))
      .def(
          "_add_anchor_spring",
          [](PythonParticles& s, py::ssize_t i, const py::object& anchor, double stiffness,
             double damping, const py::object& restLength) {
            const std::size_t p = particleIndex(s, i, "anchor_spring: particle");
            const Vec3 a = vec3(anchor, "anchor_spring: anchor");
            const double rest = restLength.is_none() ? (s.particle(p).position - a).norm()
                                                     : restLength.cast<double>();
            s.addForce(std::make_unique<AnchorSpring>(p, a, stiffness, damping, rest));
          },
          py::arg("particle"), py::arg("anchor"), py::arg("stiffness"), py::arg("damping"),
          py::arg("rest_length"))
      .def(
          "_add_plane",
          [](PythonParticles& s, const py::object& point, const py::object& normal,
             double restitution, double friction) {
            const Vec3 n = vec3(normal, "plane: normal");
            if (n.norm() == 0) throw py::value_error("plane: normal must not be zero");
            s.colliders.add(std::make_unique<PlaneCollider>(vec3(point, "plane: point"), n,
                                                            material(restitution, friction)));
          },
          py::arg("point"), py::arg("normal"), py::arg("restitution"), py::arg("friction"))
      .def(
          "_add_sphere",
          [](PythonParticles& s, const py::object& center, double radius, double restitution,
             double friction) {
            if (!(radius > 0) || !std::isfinite(radius)) {
              throw py::value_error("sphere: radius must be positive and finite, got " +
                                    std::to_string(radius));
            }
            s.colliders.add(
                std::make_unique<SphereCollider>(MotionPath::fixed(vec3(center, "sphere: center")),
                                                 radius, material(restitution, friction)));
          },
          py::arg("center"), py::arg("radius"), py::arg("restitution"), py::arg("friction"));
}

}  // namespace phase::python
