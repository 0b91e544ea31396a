// phase.methods() and phase.method_info(name): the C++ stepper registry, read-only.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"

namespace py = pybind11;

namespace phase::python {
namespace {

py::dict infoDict(const StepperInfo& info) {
  py::dict d;
  d["name"] = info.name;
  d["order"] = info.order;
  d["description"] = info.description;
  d["adaptive"] = info.adaptive;
  d["needs"] = info.needs;
  py::dict options;
  for (const auto& o : info.options)
    options[py::str(o.name)] = py::make_tuple(o.defaultValue, o.description);
  d["options"] = options;
  return d;
}

}  // namespace

void bindMethods(py::module_& m) {
  m.def("methods", &stepperNames, "Names of every method, in the registry's order.");
  m.def(
      "method_info", [](const std::string& name) { return infoDict(stepperInfo(name)); },
      py::arg("name"),
      "Order, description, adaptivity, requirements and options of one method (ValueError "
      "listing the valid names for an unknown one).");
  m.attr("default_method") = std::string(kDefaultIntegrator);
  m.def(
      "set_threads", [](int n) { setThreads(n); }, py::arg("n"),
      "Threads of the library's loops from now on (n >= 1; the default is every core). Results "
      "are bit-identical for every count.");
  m.def("threads", &threads, "The number of threads the library's loops use.");
  m.def("hardware_threads", &hardwareThreads,
        "The machine's hardware threads: set_threads' default.");
}

}  // namespace phase::python
