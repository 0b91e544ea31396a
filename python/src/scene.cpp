// Scenes from Python: phase.load_scene(path), phase.parse_scene(text), phase.builtin_scene(name,
// **parameters), and Scene.run(), which runs the scene in C++ (no Python in the loop, the GIL
// released) and returns its frames as NumPy arrays. A mistake in a scene raises
// phase.SceneError (a ValueError) with the "file:line:column: problem" message.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <memory>
#include <optional>

#include "bindings.hpp"
#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"
#include "python_rhs.hpp"

namespace py = pybind11;

namespace phase::python {
namespace {

/// The frames of one run. States are stored flat: a scene with emitters changes dimension.
struct Frames {
  std::vector<double> times, kinetic, potential, states;
  std::vector<std::size_t> sizes;
};

py::object runOne(Scene& scene, std::optional<double> duration, std::optional<double> fps,
                  std::optional<std::string> integrator, std::optional<double> dt,
                  std::optional<double> rtol, std::optional<double> atol) {
  SettingsOverrides o;
  o.duration = duration;
  o.fps = fps;
  o.integrator = std::move(integrator);
  o.dt = dt;
  o.rtol = rtol;
  o.atol = atol;
  applyOverrides(scene.settings, o);
  Frames f;
  const PhysicalSystem& system = *scene.system;
  SignalPoll signals;
  SceneRunResult r;
  {
    py::gil_scoped_release release;
    r = runScene(
        scene,
        [&](double t, std::span<const double> X) {
          f.times.push_back(t);
          const Energy e = system.energy(X);
          f.kinetic.push_back(e.kinetic);
          f.potential.push_back(e.potential);
          f.sizes.push_back(X.size());
          f.states.insert(f.states.end(), X.begin(), X.end());
        },
        // Ctrl-C: looked for after the steps, at most every 20 ms (taking the GIL costs a
        // little); KeyboardInterrupt stops the run at once.
        [&](double) { signals.poll(); });
  }
  py::dict out;
  const auto m = static_cast<py::ssize_t>(f.times.size());
  out["t"] = py::array_t<double>(m, f.times.data());
  out["kinetic"] = py::array_t<double>(m, f.kinetic.data());
  out["potential"] = py::array_t<double>(m, f.potential.data());
  const bool sameSize = std::all_of(f.sizes.begin(), f.sizes.end(),
                                    [&](std::size_t s) { return s == f.sizes.front(); });
  if (sameSize) {
    const auto n = static_cast<py::ssize_t>(f.sizes.empty() ? 0 : f.sizes.front());
    py::array_t<double> states({m, n});
    std::copy(f.states.begin(), f.states.end(), states.mutable_data());
    out["states"] = states;
  } else {  // one array per frame
    py::list states;
    std::size_t offset = 0;
    for (std::size_t size : f.sizes) {
      states.append(py::array_t<double>(static_cast<py::ssize_t>(size), f.states.data() + offset));
      offset += size;
    }
    out["states"] = states;
  }
  out["status"] = r.status == IntegrateStatus::finished ? "finished"
                  : r.status == IntegrateStatus::event  ? "event"
                                                        : "failed";
  out["message"] = r.message;
  out["failure"] = std::string(toString(r.failure));
  out["steps"] = r.stats.steps;
  out["evaluations"] = r.stats.evaluations;
  out["contacts"] = r.scene.contacts;
  out["born"] = r.scene.born;
  out["strain_corrections"] = r.scene.strainCorrections;
  return out;
}

}  // namespace

void bindScene(py::module_& m) {
  py::register_exception<SceneError>(m, "SceneError", PyExc_ValueError);

  py::class_<Scene>(m, "Scene")
      .def_readonly("source", &Scene::source)
      .def_property_readonly("dimension", [](const Scene& s) { return s.system->dimension(); })
      .def_property_readonly("is_particle_system",
                             [](const Scene& s) { return s.particles != nullptr; })
      .def_property_readonly("integrator", [](const Scene& s) { return s.settings.integrator; })
      .def_property_readonly("dt", [](const Scene& s) { return s.settings.dt; })
      .def_property_readonly("rtol", [](const Scene& s) { return s.settings.rtol; })
      .def_property_readonly("atol", [](const Scene& s) { return s.settings.atol; })
      .def_property_readonly("duration", [](const Scene& s) { return s.settings.duration; })
      .def_property_readonly("fps", [](const Scene& s) { return s.settings.fps; })
      .def("state",
           [](const Scene& s) {
             py::array_t<double> x(static_cast<py::ssize_t>(s.system->dimension()));
             s.system->getState(std::span<double>(x.mutable_data(), s.system->dimension()));
             return x;
           })
      .def("run", &runOne, py::arg("duration") = py::none(), py::arg("fps") = py::none(),
           py::arg("integrator") = py::none(), py::arg("dt") = py::none(),
           py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
           "Runs the scene from its current state (settings overridden by the arguments given) "
           "and returns a dict: t, states (frames x dimension, or a list when the dimension "
           "changes), kinetic, potential, status, message, steps, evaluations.");

  m.def(
      "load_scene", [](const std::string& path) { return loadScene(path); }, py::arg("path"),
      "Reads a scene file (TOML); phase.SceneError names file, line and column of a mistake.");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source) { return parseScene(text, source); },
      py::arg("text"), py::arg("source") = "<string>",
      "A scene from TOML text; errors name `source`, line and column.");
  m.def(
      "builtin_scene",
      [](const std::string& name, const std::map<std::string, double>& parameters) {
        Parameters p(parameters.begin(), parameters.end());
        return builtinScene(name, p);
      },
      py::arg("name"), py::arg("parameters") = std::map<std::string, double>{},
      "A built-in system (phase.builtin_systems()) as a scene.");
  m.def("builtin_systems", [] {
    std::vector<std::string> names;
    for (const auto& s : builtinSystems())
      names.push_back(s.name);
    return names;
  });
}

}  // namespace phase::python
