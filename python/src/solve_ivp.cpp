// The core of phase.solve_ivp: phase::integrate on a PythonRhsSystem, with output at t_eval
// (or every step), events and the samples from which phase/_ivp.py builds the dense output.
// Everything here is in the driver's time s = direction * t (the C++ drivers integrate
// forwards only); phase/_ivp.py converts back.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include "bindings.hpp"
#include "phase/ode/error_controlled.hpp"
#include "phase/ode/hermite.hpp"
#include "phase/ode/integrate.hpp"
#include "python_rhs.hpp"

namespace py = pybind11;

namespace phase::python {
namespace {

/// Every state an event function saw where its root may lie: its evaluations inside a step
/// (made only while locating a root) and the step ends where its sign changed. The driver
/// returns an event's root as one of those points (root_finding.hpp), so the state at an
/// event is looked up here exactly, at no extra cost.
struct EventRecord {
  py::object g;
  double lastEnd = -std::numeric_limits<double>::infinity();
  double gLastEnd = 0;
  std::vector<double> times;
  std::vector<double> states;  // n per time
};

/// The method's interpolant sampled on each step at `nodes` Chebyshev–Lobatto points: exact
/// for a polynomial continuous extension of degree < nodes, which phase/_ivp.py evaluates by
/// barycentric interpolation.
struct DenseSamples {
  std::size_t nodes = 0;
  std::vector<double> breaks;   // step boundaries, ascending in s
  std::vector<double> samples;  // per step: nodes x n
  double node(std::size_t j, double a, double b) const {
    const double c =
        std::cos(std::numbers::pi * static_cast<double>(j) / static_cast<double>(nodes - 1));
    return j == 0 ? a : j + 1 == nodes ? b : a + (b - a) * 0.5 * (1 - c);
  }
};

py::array_t<double> matrix(const std::vector<double>& values, std::size_t rows, std::size_t cols) {
  py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  std::copy(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rows * cols),
            a.mutable_data());
  return a;
}

py::dict solveIvpCore(py::object fun, py::tuple args, double s0, double s1, std::vector<double> y0,
                      double direction, const std::string& method,
                      const std::map<std::string, std::string>& methodOptions,
                      std::vector<double> outputTimes, bool dense, py::list events,
                      double firstStep, double maxStep, double rtol, std::vector<double> atol,
                      py::object jac, py::object jacSparsity) {
  const std::size_t n = y0.size();
  MethodOptions mo;
  for (const auto& [k, v] : methodOptions)
    mo.set(k, v);
  std::unique_ptr<Stepper> stepper = makeStepper(method, mo);
  const StepperInfo& info = stepperInfo(method);
  if (!info.needs.empty()) {
    throw py::value_error("method '" + method + "' needs a " + info.needs +
                          ", which a right-hand side fun(t, y) is not; choose a method from "
                          "phase.methods() whose method_info(name)['needs'] is empty");
  }
  auto* controlled = dynamic_cast<ErrorControlledStepper*>(stepper.get());
  const bool adaptive = controlled != nullptr && controlled->hasErrorEstimate();
  if (!adaptive && !(firstStep > 0)) {
    throw py::value_error("method '" + method +
                          "' takes fixed steps: give first_step, its step size");
  }

  PythonRhsSystem system(fun, args, y0, direction, jac, jacSparsity);

  IntegrateOptions o;
  o.method = method;
  o.dt = firstStep;
  o.rtol = rtol;
  if (atol.size() == 1) {
    o.atol = atol[0];
  } else {
    o.atolPerComponent = atol;
  }
  o.hmax = maxStep;
  o.outputTimes = outputTimes;
  std::vector<double> outT, outY;
  o.observer = [&](double s, std::span<const double> X) {
    outT.push_back(s);
    outY.insert(outY.end(), X.begin(), X.end());
  };

  std::vector<EventRecord> records(events.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    py::tuple e = events[i].cast<py::tuple>();
    records[i].g = e[0];
    Event ev;
    const double dirFlag = e[2].cast<double>();
    ev.direction = dirFlag > 0   ? EventDirection::rising
                   : dirFlag < 0 ? EventDirection::falling
                                 : EventDirection::both;
    ev.terminal = e[1].cast<bool>();
    ev.g = [&records, &args, i, direction](double s, std::span<const double> X) {
      EventRecord& r = records[i];
      double value = 0;
      {
        py::gil_scoped_acquire gil;
        checkSignals();
        py::object v = r.g(direction * s, copyToArray(X), *args);
        double out[1];
        readVector(v, out, "the value returned by an event function");
        value = out[0];
      }
      const bool stepEnd = s > r.lastEnd;
      const bool keep = !stepEnd || (std::isfinite(r.lastEnd) && (value == 0 || r.gLastEnd == 0 ||
                                                                  (value > 0) != (r.gLastEnd > 0)));
      if (keep) {
        r.times.push_back(s);
        r.states.insert(r.states.end(), X.begin(), X.end());
      }
      if (stepEnd) {
        r.lastEnd = s;
        r.gLastEnd = value;
      }
      return value;
    };
    o.events.push_back(std::move(ev));
  }

  DenseSamples d;
  std::vector<double> sample(n), fPrev(n), fNow(n), xPrev(n);
  double lastEnd = s0;
  if (dense) {
    d.nodes = static_cast<std::size_t>(std::max(stepper->order(), 3) + 1);
    d.breaks.push_back(s0);
    xPrev = y0;
    if (!adaptive) system.evaluateDerivatives(xPrev, s0, fPrev);
    o.betweenSteps = [&](double a, double b) {
      if (adaptive) {
        // The ends are the steps' own states, so that sol(t) == y at every step's end.
        controlled->prepareInterpolation(system);
        d.samples.insert(d.samples.end(), xPrev.begin(), xPrev.end());
        for (std::size_t j = 1; j + 1 < d.nodes; ++j) {
          controlled->interpolate(d.node(j, a, b), sample);
          d.samples.insert(d.samples.end(), sample.begin(), sample.end());
        }
        const auto x = system.state();
        d.samples.insert(d.samples.end(), x.begin(), x.end());
        std::copy(x.begin(), x.end(), xPrev.begin());
      } else {  // a cubic Hermite between the step's ends
        const auto x = system.state();
        system.evaluateDerivatives(x, b, fNow);
        for (std::size_t j = 0; j < d.nodes; ++j) {
          hermiteInterpolate(a, xPrev, fPrev, b, x, fNow, d.node(j, a, b), sample);
          d.samples.insert(d.samples.end(), sample.begin(), sample.end());
        }
        std::copy(x.begin(), x.end(), xPrev.begin());
        std::swap(fPrev, fNow);
      }
      d.breaks.push_back(b);
      lastEnd = b;
      return false;
    };
  }

  IntegrateResult r;
  {
    // The GIL stays held: every call of f takes it, and taking it at each call cost about
    // 0.1 us of a 1 us call (python/bench). Other threads still run: the interpreter hands the
    // GIL over at its switch interval while f's bytecode runs (test_methods.py).
    r = integrate(system, *stepper, s0, s1, o);
    // A terminal event ends inside a step the hook never saw: sample it up to the event.
    if (dense && adaptive && r.status == IntegrateStatus::event && r.t > lastEnd) {
      d.samples.insert(d.samples.end(), xPrev.begin(), xPrev.end());
      for (std::size_t j = 1; j + 1 < d.nodes; ++j) {
        controlled->interpolate(d.node(j, lastEnd, r.t), sample);
        d.samples.insert(d.samples.end(), sample.begin(), sample.end());
      }
      const auto x = system.state();
      d.samples.insert(d.samples.end(), x.begin(), x.end());
      d.breaks.push_back(r.t);
    }
  }

  py::dict out;
  out["t"] = py::array_t<double>(static_cast<py::ssize_t>(outT.size()), outT.data());
  out["y"] = matrix(outY, outT.size(), n);
  out["status"] = r.status == IntegrateStatus::finished ? 0
                  : r.status == IntegrateStatus::event  ? 1
                                                        : -1;
  out["message"] =
      r.status == IntegrateStatus::finished
          ? std::string("The solver successfully reached the end of the integration interval.")
      : r.status == IntegrateStatus::event ? std::string("A termination event occurred.")
                                           : r.message;
  out["failure"] = std::string(toString(r.failure));
  out["t_final"] = r.t;
  out["y_final"] = copyToArray(system.state());
  out["nfev"] = system.evaluations();
  out["njev"] = std::max<std::uint64_t>(system.jacobianEvaluations(), r.stats.jacobians);
  out["nlu"] = r.stats.factorizations;
  out["nsteps"] = r.stats.steps;
  out["nrejected"] = r.stats.rejected;
  py::list tEvents, yEvents;
  for (std::size_t i = 0; i < records.size(); ++i) {
    std::vector<double> ts, ys;
    for (const EventHit& hit : r.events) {
      if (hit.index != i) continue;
      ts.push_back(hit.t);
      const EventRecord& rec = records[i];
      // The recorded point nearest the root (exactly the root, see EventRecord).
      std::size_t best = 0;
      double bestDistance = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < rec.times.size(); ++k) {
        const double dist = std::abs(rec.times[k] - hit.t);
        if (dist < bestDistance) {
          bestDistance = dist;
          best = k;
        }
      }
      if (rec.times.empty()) {
        ys.insert(ys.end(), system.state().begin(), system.state().end());
      } else {
        ys.insert(ys.end(), rec.states.begin() + static_cast<std::ptrdiff_t>(best * n),
                  rec.states.begin() + static_cast<std::ptrdiff_t>((best + 1) * n));
      }
    }
    tEvents.append(py::array_t<double>(static_cast<py::ssize_t>(ts.size()), ts.data()));
    yEvents.append(matrix(ys, ts.size(), n));
  }
  out["t_events"] = tEvents;
  out["y_events"] = yEvents;
  if (dense) {
    const std::size_t steps = d.breaks.size() - 1;
    py::array_t<double> samples({static_cast<py::ssize_t>(steps), static_cast<py::ssize_t>(d.nodes),
                                 static_cast<py::ssize_t>(n)});
    std::copy(d.samples.begin(), d.samples.end(), samples.mutable_data());
    out["breaks"] = py::array_t<double>(static_cast<py::ssize_t>(d.breaks.size()), d.breaks.data());
    out["samples"] = samples;
  }
  return out;
}

}  // namespace

void bindSolveIvp(py::module_& m) {
  m.def("_solve_ivp_core", &solveIvpCore, py::arg("fun"), py::arg("args"), py::arg("s0"),
        py::arg("s1"), py::arg("y0"), py::arg("direction"), py::arg("method"),
        py::arg("method_options"), py::arg("output_times"), py::arg("dense"), py::arg("events"),
        py::arg("first_step"), py::arg("max_step"), py::arg("rtol"), py::arg("atol"),
        py::arg("jac"), py::arg("jac_sparsity"),
        "The C++ half of phase.solve_ivp (times in s = direction * t); use phase.solve_ivp.");
}

}  // namespace phase::python
