// Work–precision: phase's adaptive methods and Boost.Odeint's runge_kutta_dopri5 (controlled
// and dense output) and runge_kutta_fehlberg78 on the Arenstorf orbit and the Pleiades problem
// (tests/data), tolerances 1e-4 ... 1e-12. Methods are compared at equal achieved
// error (log evaluations interpolated against log error), since the codes' tolerances mean
// different norms. Prints a table and writes the raw points for bench/work_precision.gp.
//   phase_bench_work_precision [data file, default out/bench/work_precision.dat]
#include <fmt/format.h>
#include <boost/numeric/odeint.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "support/reference.hpp"
#include "support/reference_odes.hpp"

namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Rhs = std::function<void(const double* y, double* dy)>;

/// The numbers after a chain of keys in problems.json (the tests' reader).
std::vector<double> referenceNumbers(std::initializer_list<std::string> keys) {
  return phase::reference::numbers(keys);
}

struct Problem {
  std::string name;
  Rhs f;
  State y0;
  double tEnd;
  State yEnd;  // reference solution
};

Problem arenstorf() {
  const double mu = referenceNumbers({"arenstorf", "mu"}).at(0);
  Rhs f = [mu](const double* y, double* dy) { phase::reference::arenstorf(mu, y, dy); };
  const State y0 = referenceNumbers({"arenstorf", "y0"});
  return {"arenstorf", f, y0, referenceNumbers({"arenstorf", "t_end"}).at(0), y0};
}

Problem pleiades() {
  Rhs f = [](const double* y, double* dy) {
    const double* x = y;
    const double* yy = y + 7;
    for (int i = 0; i < 7; ++i) {
      dy[i] = y[14 + i];
      dy[7 + i] = y[21 + i];
      double ax = 0, ay = 0;
      for (int j = 0; j < 7; ++j) {
        if (j == i) continue;
        const double dx = x[j] - x[i], dyy = yy[j] - yy[i];
        const double r3 = std::pow(dx * dx + dyy * dyy, 1.5);
        ax += (j + 1) * dx / r3;
        ay += (j + 1) * dyy / r3;
      }
      dy[14 + i] = ax;
      dy[21 + i] = ay;
    }
  };
  State y0;
  for (const char* key : {"x0", "y0", "vx0", "vy0"}) {
    const auto part = referenceNumbers({"pleiades", key});
    y0.insert(y0.end(), part.begin(), part.end());
  }
  return {"pleiades", f, y0, referenceNumbers({"pleiades", "t_end"}).at(0),
          referenceNumbers({"pleiades", "y_end"})};
}

struct Point {
  std::string method;
  double tol = 0, error = 0, wall = 0;
  std::uint64_t evaluations = 0;
  long rejected = -1;  // -1: the code does not report it
};

double maxError(const State& y, const State& reference) {
  double e = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    e = std::max(e, std::abs(y[i] - reference[i]));
  return e;
}

/// Runs `once` repeatedly for at least 20 ms and returns the mean wall time of one run.
template <class F>
double timed(F&& once) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int runs = 0;
  double elapsed = 0;
  do {
    once();
    ++runs;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < 0.02 && runs < 1000);
  return elapsed / runs;
}

/// A phase method run with a controller other than its own default (the label names both).
struct PhaseVariant {
  std::string label, method;
  std::optional<phase::ControllerKind> controller;
  std::optional<phase::ControllerLimits> limits;
};

Point runPhase(const Problem& p, const PhaseVariant& variant, double tol) {
  const std::string& method = variant.method;
  Point point{variant.label, tol};
  State y;
  phase::IntegrateResult r;
  const auto once = [&] {
    auto system = phase::makeOdeSystem(
        [&p](std::span<const double> X, double, std::span<double> dX) { p.f(X.data(), dX.data()); },
        p.y0);
    phase::IntegrateOptions o;
    o.method = method;
    o.rtol = o.atol = tol;
    o.controller = variant.controller;
    o.controllerLimits = variant.limits;
    r = phase::integrate(system, 0.0, p.tEnd, o);
    y.assign(system.state().begin(), system.state().end());
  };
  point.wall = timed(once);
  point.error = maxError(y, p.yEnd);
  point.evaluations = r.stats.evaluations;
  point.rejected = static_cast<long>(r.stats.rejected);
  return point;
}

/// Boost.Odeint's controlled stepper driven step by step, so that rejections can be counted
/// (the same loop as odeint::integrate_adaptive).
template <class Stepper>
Point runOdeintControlled(const Problem& p, const std::string& name, Stepper stepper, double tol) {
  Point point{name, tol};
  State y;
  std::uint64_t evaluations = 0;
  long rejected = 0;
  const auto once = [&] {
    evaluations = 0;
    rejected = 0;
    auto controlled = odeint::make_controlled(tol, tol, stepper);
    const auto sys = [&](const State& x, State& dx, double) {
      ++evaluations;
      p.f(x.data(), dx.data());
    };
    y = p.y0;
    double t = 0, dt = 1e-3;
    while (t < p.tEnd) {
      if (t + dt > p.tEnd) dt = p.tEnd - t;
      if (controlled.try_step(sys, y, t, dt) == odeint::fail) ++rejected;
    }
  };
  point.wall = timed(once);
  point.error = maxError(y, p.yEnd);
  point.evaluations = evaluations;
  point.rejected = rejected;
  return point;
}

Point runOdeintDense(const Problem& p, double tol) {
  Point point{"odeint_dopri5_dense", tol};
  State y;
  std::uint64_t evaluations = 0;
  const auto once = [&] {
    evaluations = 0;
    auto dense = odeint::make_dense_output(tol, tol, odeint::runge_kutta_dopri5<State>());
    const auto sys = [&](const State& x, State& dx, double) {
      ++evaluations;
      p.f(x.data(), dx.data());
    };
    y = p.y0;
    odeint::integrate_adaptive(dense, sys, y, 0.0, p.tEnd, 1e-3);
  };
  point.wall = timed(once);
  point.error = maxError(y, p.yEnd);
  point.evaluations = evaluations;
  return point;
}

/// log10(evaluations) at log10(error) = target, interpolated linearly between the two runs
/// whose errors bracket it; NaN outside the measured range.
double evaluationsAt(const std::vector<Point>& points, double target) {
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const double e0 = std::log10(points[i].error), e1 = std::log10(points[i + 1].error);
    const double lt = std::log10(target);
    if ((e0 - lt) * (e1 - lt) <= 0 && e0 != e1) {
      const double w = (lt - e0) / (e1 - e0);
      const double n0 = std::log10(static_cast<double>(points[i].evaluations));
      const double n1 = std::log10(static_cast<double>(points[i + 1].evaluations));
      return std::pow(10.0, n0 + w * (n1 - n0));
    }
  }
  return NAN;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dataPath = argc > 1 ? argv[1] : "out/bench/work_precision.dat";
  std::filesystem::create_directories(dataPath.parent_path());
  std::ofstream data(dataPath);
  data << "# problem method tol error evaluations rejected wall_s\n";

  const std::vector<std::string> phaseMethods = {"bs3",    "dopri5", "tsit5",
                                                 "dop853", "vern7",  "vern9"};
  // Each method runs with its own default controller; these variants show what other
  // settings would give (not counted as "best phase"): dop853 with the PI control and bounds
  // that every method shared before the per-method defaults, and vern7 and vern9 with DOP853's.
  const phase::ControllerLimits dopri5Limits{.safety = 0.9, .minFactor = 0.2, .maxFactor = 10};
  const std::vector<PhaseVariant> variants = {
      {"dop853_pi", "dop853", phase::ControllerKind::pi, dopri5Limits},
      {"dop853_pid", "dop853", phase::ControllerKind::pid, dopri5Limits},
      {"vern7_i", "vern7", phase::ControllerKind::i,
       phase::ControllerLimits{.safety = 0.9, .minFactor = 0.333, .maxFactor = 6}},
      {"vern9_i", "vern9", phase::ControllerKind::i,
       phase::ControllerLimits{.safety = 0.9, .minFactor = 0.333, .maxFactor = 6}},
  };
  const std::vector<std::string> odeintMethods = {"odeint_dopri5", "odeint_dopri5_dense",
                                                  "odeint_fehlberg78"};
  const std::vector<double> targets = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  for (const Problem& p : {arenstorf(), pleiades()}) {
    std::map<std::string, std::vector<Point>> runs;
    fmt::print("\n{}: error at t_end (max norm) against f evaluations\n", p.name);
    fmt::print("{:<20} {:>8} {:>10} {:>9} {:>8} {:>10}\n", "method", "tol", "error", "f evals",
               "rejected", "wall ms");
    // 1e-4 ... 1e-12 as asked, and on to 1e-14 so that the fifth-order methods' errors reach
    // 1e-9 ... 1e-10 too (Arenstorf's data limit its error to about 1e-10).
    for (int k = 4; k <= 14; ++k) {
      const double tol = std::pow(10.0, -k);
      std::vector<Point> points;
      for (const auto& m : phaseMethods)
        if (m != "bs3" || k <= 8)
          points.push_back(runPhase(p, {m, m, {}, {}}, tol));  // bs3: slow below
      for (const auto& v : variants)
        points.push_back(runPhase(p, v, tol));
      points.push_back(
          runOdeintControlled(p, "odeint_dopri5", odeint::runge_kutta_dopri5<State>(), tol));
      points.push_back(runOdeintDense(p, tol));
      points.push_back(runOdeintControlled(p, "odeint_fehlberg78",
                                           odeint::runge_kutta_fehlberg78<State>(), tol));
      for (const auto& pt : points) {
        runs[pt.method].push_back(pt);
        fmt::print("{:<20} {:>8.0e} {:>10.2e} {:>9} {:>8} {:>10.3f}\n", pt.method, pt.tol, pt.error,
                   pt.evaluations, pt.rejected < 0 ? std::string("-") : std::to_string(pt.rejected),
                   pt.wall * 1e3);
        data << p.name << ' ' << pt.method << ' ' << pt.tol << ' ' << pt.error << ' '
             << pt.evaluations << ' ' << pt.rejected << ' ' << pt.wall << '\n';
      }
    }
    data << "\n\n";  // gnuplot index separator between problems

    fmt::print("\n{}: f evaluations at equal achieved error (interpolated in log-log)\n", p.name);
    fmt::print("{:<20}", "method");
    for (double e : targets)
      fmt::print(" {:>9.0e}", e);
    fmt::print("\n");
    std::map<std::string, std::vector<double>> at;
    for (const auto& [method, points] : runs) {
      fmt::print("{:<20}", method);
      for (double e : targets) {
        at[method].push_back(evaluationsAt(points, e));
        fmt::print(" {:>9.0f}", at[method].back());
      }
      fmt::print("\n");
    }
    const auto best = [&](const std::vector<std::string>& methods, std::size_t i) {
      double b = INFINITY;
      for (const auto& m : methods)
        if (std::isfinite(at[m][i])) b = std::min(b, at[m][i]);
      return std::isfinite(b) ? b : NAN;
    };
    fmt::print("{:<20}", "dopri5/odeint_dp5");
    for (std::size_t i = 0; i < targets.size(); ++i)
      fmt::print(" {:>9.3f}", at["dopri5"][i] / best({"odeint_dopri5", "odeint_dopri5_dense"}, i));
    fmt::print("\n{:<20}", "best phase/odeint");
    for (std::size_t i = 0; i < targets.size(); ++i)
      fmt::print(" {:>9.3f}", best(phaseMethods, i) / best(odeintMethods, i));
    fmt::print("\n");
  }
  fmt::print("\nraw points: {}\n", dataPath.string());
  return 0;
}
