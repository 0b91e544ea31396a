// phase.OdeSystem, to subclass in Python (the seed's interface: dimension, get_state,
// set_state, evaluate_derivatives), and phase.integrate(system, t0, t1, ...), the C++ driver
// with the same options as phase::IntegrateOptions. The buffers are handed to Python as NumPy
// views of the C++ memory (no copies), valid only during the call.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <initializer_list>
#include <string>
#include <typeinfo>

#include "bindings.hpp"
#include "particles.hpp"
#include "phase/ode/integrate.hpp"
#include "python_rhs.hpp"

namespace py = pybind11;

namespace phase::python {
namespace {

/// A view of C++ memory as a 1-D NumPy array; read-only unless `writable`. Made with NumPy's C
/// API directly (pybind11's array_t constructor costs several times more per call): the array
/// does not own the memory, so NumPy neither copies nor frees it.
py::object view(const double* data, std::size_t n, bool writable) {
  const auto& api = py::detail::npy_api::get();
  const Py_intptr_t size = static_cast<Py_intptr_t>(n);
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  if (descr == nullptr) throw py::error_already_set();
  const int flags = py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ |
                    py::detail::npy_api::NPY_ARRAY_ALIGNED_ |
                    (writable ? py::detail::npy_api::NPY_ARRAY_WRITEABLE_ : 0);
  // NewFromDescr steals the reference to descr.
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, 1, &size, nullptr,
                                          const_cast<double*>(data), flags, nullptr);
  if (a == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(a);
}

/// method(args...) by vectorcall (no argument tuple).
void callMethod(const py::function& method, std::initializer_list<PyObject*> args) {
  PyObject* argv[4];
  std::size_t k = 0;
  for (PyObject* a : args)
    argv[k++] = a;
  py::object r =
      py::reinterpret_steal<py::object>(PyObject_Vectorcall(method.ptr(), argv, k, nullptr));
  if (!r) throw py::error_already_set();
}

class PyOdeSystem : public OdeSystem {
 public:
  std::size_t dimension() const override {
    py::gil_scoped_acquire gil;
    py::object n = method("dimension")();
    try {
      return n.cast<std::size_t>();
    } catch (const py::cast_error&) {
      throw py::type_error("OdeSystem.dimension() must return a non-negative int");
    }
  }
  void getState(std::span<double> X) const override {
    py::gil_scoped_acquire gil;
    static PyObject* const name = PyUnicode_InternFromString("get_state");
    callOverride(name, {view(X.data(), X.size(), true).ptr()});
  }
  void setState(std::span<const double> X) override {
    py::gil_scoped_acquire gil;
    static PyObject* const name = PyUnicode_InternFromString("set_state");
    callOverride(name, {view(X.data(), X.size(), false).ptr()});
  }
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override {
    py::gil_scoped_acquire gil;
    checkSignals();
    const py::object x = view(X.data(), X.size(), false);
    const py::object time = py::reinterpret_steal<py::object>(PyFloat_FromDouble(t));
    if (!time) throw py::error_already_set();
    const py::object dx = view(dXdt.data(), dXdt.size(), true);
    static PyObject* const name = PyUnicode_InternFromString("evaluate_derivatives");
    callOverride(name, {x.ptr(), time.ptr(), dx.ptr()});
  }

 private:
  /// self.name(args...) by PyObject_VectorcallMethod: no bound method, no argument tuple and
  /// none of get_override's checks (a frame inspection per call), which cost most of a call
  /// when the method itself is cheap. The methods are pure virtual in C++, so there is no base
  /// implementation that the override could recurse into.
  void callOverride(PyObject* name, std::initializer_list<PyObject*> args) const {
    if (name == nullptr) throw py::error_already_set();
    const py::handle self = py::detail::get_object_handle(
        static_cast<const OdeSystem*>(this), py::detail::get_type_info(typeid(OdeSystem)));
    if (!self) {  // not a Python instance: the slow path names the problem
      callMethod(method(PyUnicode_AsUTF8(name)), args);
      return;
    }
    PyObject* argv[4];
    argv[0] = self.ptr();
    std::size_t k = 1;
    for (PyObject* a : args)
      argv[k++] = a;
    py::object r =
        py::reinterpret_steal<py::object>(PyObject_VectorcallMethod(name, argv, k, nullptr));
    if (!r) {
      py::error_already_set error;  // fetched: HasAttr must not run with an error set
      if (error.matches(PyExc_AttributeError) && PyObject_HasAttr(self.ptr(), name) == 0) {
        throw py::type_error(std::string("a phase.OdeSystem subclass must define ") +
                             PyUnicode_AsUTF8(name) + "() (and call OdeSystem.__init__(self))");
      }
      throw error;  // raised inside the method: as it is
    }
  }

  py::function method(const char* name) const {
    py::function f = py::get_override(static_cast<const OdeSystem*>(this), name);
    if (!f) {
      throw py::type_error(std::string("a phase.OdeSystem subclass must define ") + name +
                           "() (and call OdeSystem.__init__(self))");
    }
    return f;
  }
};

std::string statusName(IntegrateStatus s) {
  return s == IntegrateStatus::finished ? "finished"
         : s == IntegrateStatus::event  ? "event"
                                        : "failed";
}

/// What phase.integrate returns: the C++ result, and the output when output_times were given.
struct IntegrateReport {
  IntegrateResult result;
  std::vector<double> times, states;
  std::size_t n = 0;
};

IntegrateReport integrateSystem(OdeSystem& system, double t0, double t1, const std::string& method,
                                double dt, bool adaptive, double rtol, double atol, double maxStep,
                                std::uint64_t maxSteps, int maxStepSplits,
                                std::vector<double> outputTimes,
                                const std::map<std::string, std::string>& methodOptions) {
  MethodOptions mo;
  for (const auto& [k, v] : methodOptions)
    mo.set(k, v);
  std::unique_ptr<Stepper> stepper = makeStepper(method, mo);
  IntegrateOptions o;
  o.method = method;
  o.dt = dt;
  o.adaptive = adaptive;
  o.rtol = rtol;
  o.atol = atol;
  o.hmax = maxStep;
  o.maxSteps = maxSteps;
  o.maxStepSplits = maxStepSplits;
  IntegrateReport report;
  const bool output = !outputTimes.empty();
  o.outputTimes = std::move(outputTimes);
  if (output) {
    o.observer = [&report](double t, std::span<const double> X) {
      report.times.push_back(t);
      report.n = X.size();
      report.states.insert(report.states.end(), X.begin(), X.end());
    };
  }
  // A C++ system (a phase.ParticleSystem) runs with no Python in the loop: Ctrl-C is looked for
  // after its steps (a Python subclass checks before each call of evaluate_derivatives), and its
  // colliders act after each step as in a scene.
  SignalPoll signals;
  if (dynamic_cast<const PyOdeSystem*>(&system) == nullptr) {
    auto* particles = dynamic_cast<PythonParticles*>(&system);
    const bool colliders = particles != nullptr && !particles->colliders.empty();
    if (colliders) {
      // As a scene with colliders: fixed steps (an adaptive step would cross a collider far and
      // be projected back only at its end), every one followed by the colliders' response.
      if (!(dt > 0)) {
        throw py::value_error(
            "this ParticleSystem has colliders, which act between steps: it runs at fixed steps "
            "of dt (as a scene with colliders does), so give dt > 0");
      }
      o.adaptive = false;
      // Output times are step ends (whole steps of at most dt fill each interval), never
      // interpolated across a step the colliders changed afterwards.
      o.stepsEndOnOutputTimes = true;
      // A method that holds contacts in its solve (baraff_witkin) has them from the first step.
      particles->setContactColliders(&particles->colliders);
    }
    o.betweenSteps = [&signals, particles, colliders](double, double tEnd) {
      signals.poll();
      return colliders && particles->colliders.resolve(*particles, tEnd) > 0;
    };
  }
  py::gil_scoped_release release;
  report.result = integrate(system, *stepper, t0, t1, o);
  return report;
}

}  // namespace

void bindOdeSystem(py::module_& m) {
  py::class_<OdeSystem, PyOdeSystem>(m, "OdeSystem",
                                     "Subclass it: dimension(), get_state(x), set_state(x), "
                                     "evaluate_derivatives(x, t, dxdt). x and dxdt are NumPy "
                                     "views of the solver's buffers, valid during the call only; "
                                     "write into x (get_state) and dxdt in place.")
      .def(py::init<>())
      .def(
          "state",
          [](const OdeSystem& s) {
            std::vector<double> x(s.dimension());
            s.getState(x);
            return copyToArray(x);
          },
          "A copy of the current state (get_state into a new array).");

  py::class_<IntegrateReport>(m, "IntegrateResult")
      .def_property_readonly("t", [](const IntegrateReport& r) { return r.result.t; })
      .def_property_readonly("status",
                             [](const IntegrateReport& r) { return statusName(r.result.status); })
      .def_property_readonly("ok", [](const IntegrateReport& r) { return r.result.ok(); })
      .def_property_readonly("message", [](const IntegrateReport& r) { return r.result.message; })
      .def_property_readonly(
          "failure",
          [](const IntegrateReport& r) { return std::string(toString(r.result.failure)); },
          "Why the run failed: none, diverged, step_too_small, too_many_steps, solver_failed, "
          "newton_failed or singular_matrix.")
      .def_property_readonly("steps", [](const IntegrateReport& r) { return r.result.stats.steps; })
      .def_property_readonly("rejected",
                             [](const IntegrateReport& r) { return r.result.stats.rejected; })
      .def_property_readonly("evaluations",
                             [](const IntegrateReport& r) { return r.result.stats.evaluations; })
      .def_property_readonly(
          "output_evaluations",
          [](const IntegrateReport& r) { return r.result.stats.outputEvaluations; })
      .def_property_readonly("jacobians",
                             [](const IntegrateReport& r) { return r.result.stats.jacobians; })
      .def_property_readonly("factorizations",
                             [](const IntegrateReport& r) { return r.result.stats.factorizations; })
      .def_property_readonly(
          "split_steps", [](const IntegrateReport& r) { return r.result.stats.splitSteps; },
          "Fixed steps taken in halves because Newton failed on them whole (max_step_splits).")
      .def_property_readonly(
          "split_pieces", [](const IntegrateReport& r) { return r.result.stats.splitPieces; },
          "The pieces those split steps were taken in (a step halved once is 2 pieces).")
      .def_property_readonly("times",
                             [](const IntegrateReport& r) {
                               return py::array_t<double>(static_cast<py::ssize_t>(r.times.size()),
                                                          r.times.data());
                             })
      .def_property_readonly(
          "states",
          [](const IntegrateReport& r) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(r.times.size()), static_cast<py::ssize_t>(r.n)});
            std::copy(r.states.begin(), r.states.end(), a.mutable_data());
            return a;
          },
          "One row per output time.")
      .def("__repr__", [](const IntegrateReport& r) {
        return "<phase.IntegrateResult " + statusName(r.result.status) +
               " at t=" + std::to_string(r.result.t) + ", " + std::to_string(r.result.stats.steps) +
               " steps>";
      });

  m.def("_integrate", &integrateSystem, py::arg("system"), py::arg("t0"), py::arg("t1"),
        py::arg("method"), py::arg("dt"), py::arg("adaptive"), py::arg("rtol"), py::arg("atol"),
        py::arg("max_step"), py::arg("max_steps"), py::arg("max_step_splits"),
        py::arg("output_times"), py::arg("method_options"));
}

}  // namespace phase::python
