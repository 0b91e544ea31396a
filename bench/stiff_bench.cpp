// Stiff problems side by side in one binary: SUNDIALS CVODE (BDF, dense direct solver) against
// phase's rodas4, rodas5p, radau5, bdf, auto, auto_rodas5p (auto with stiff = rodas5p only) and
// rosenbrock23 (at rtol >= 1e-6) on Robertson
// (to t = 1e11), HIRES, the Oregonator and Van der Pol (epsilon = 1e-6), each in two columns:
// the analytic Jacobian given to both codes (CVODE through CVodeSetJacFn) and neither given one
// (CVODE's dense difference quotients, phase's dense differences), at rtol 1e-4 ... 1e-10 with
// atol scaled per problem as in tests/ode/stiff_runs.hpp. Each row is the fastest of 3 runs.
// Prints markdown tables and writes the rows to a data file (bench/stiff_rows.hpp) for
// bench/stiff_work_precision.gp and phase_stiff_verdict. Then the Baraff-Witkin cloth step at
// 32x32 and 64x64.
//
// Usage: phase_bench_stiff [data file]   (default out/bench/stiff.dat; the directory must exist)
// PHASE_BENCH_NO_CLOTH=1 leaves the cloth table out.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../tests/ode/stiff_problems.hpp"
#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/method_options.hpp"
#include "stiff_cvode.hpp"
#include "stiff_rows.hpp"
#include "support/cloth_patch.hpp"
#include "support/reference.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using phase::bench::StiffRow;

double worstRelative(const std::vector<double>& y, const std::vector<double>& reference) {
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return worst;
}

template <class System>
std::unique_ptr<phase::OdeSystem> boxed(System system) {
  return std::make_unique<System>(std::move(system));
}

struct Problem {
  std::string name, title;
  double t1;
  std::vector<double> reference;
  std::function<std::vector<double>(double)> atol;  // per component, for an rtol
  std::function<std::unique_ptr<phase::OdeSystem>(bool analytic)> make;
};

std::vector<Problem> problems() {
  using namespace phase::test;
  return {
      {"robertson", "Robertson (t = 1e11)", 1e11, referenceArray({"robertson", "y_end"}),
       [](double rtol) {
         return std::vector<double>{rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
       },
       [](bool analytic) {
         return analytic ? boxed(Robertson()) : boxed(robertsonWithoutJacobian());
       }},
      {"hires", "HIRES (t = 321.8122)", 321.8122, referenceArray({"hires", "y_end"}),
       [](double rtol) { return std::vector<double>(8, rtol * 1e-4); },
       [](bool analytic) { return analytic ? boxed(hiresWithJacobian()) : boxed(hires()); }},
      {"orego", "Oregonator (t = 360)", 360.0, referenceArray({"orego", "y_end"}),
       [](double rtol) { return std::vector<double>(3, rtol * 1e-2); },
       [](bool analytic) { return analytic ? boxed(oregoWithJacobian()) : boxed(orego()); }},
      {"vdpol", "Van der Pol, epsilon = 1e-6 (t = 2)", 2.0,
       std::vector<double>(kVanDerPolAt2, kVanDerPolAt2 + 2),
       [](double rtol) { return std::vector<double>(2, rtol); },
       [](bool analytic) {
         return analytic ? boxed(vanDerPolWithJacobian()) : boxed(vanDerPol());
       }},
  };
}

StiffRow runCvode(const Problem& p, bool analytic, double rtol) {
  auto system = p.make(analytic);
  const auto r = phase::bench::runCvodeDense(*system, p.t1, rtol, p.atol(rtol), analytic);
  StiffRow row{p.name, analytic ? "analytic" : "neither", "cvode", rtol};
  row.ok = r.ok;
  if (!r.ok) {
    std::fprintf(stderr, "CVODE failed on %s (%s) at rtol %g: flag %d at t = %g\n", p.name.c_str(),
                 row.column.c_str(), rtol, r.flag, r.tReached);
  }
  row.wall = r.wall;
  row.steps = r.steps;
  row.rejected = r.rejected;
  row.f = r.f;
  row.jacobians = r.jacobians;
  row.factorizations = r.setups;
  row.error = worstRelative(r.y, p.reference);
  return row;
}

StiffRow runPhase(const Problem& p, bool analytic, const std::string& method, double rtol) {
  auto system = p.make(analytic);
  phase::IntegrateOptions options;
  options.rtol = rtol;
  options.atolPerComponent = p.atol(rtol);
  options.maxSteps = 1'000'000;
  const auto start = Clock::now();  // the stepper is made inside, as CVODE's memory is
  // auto_rodas5p: auto with rodas5p as its stiff method at every rtol (its default takes radau5
  // below rtol 1e-8).
  const bool autoRodas5p = method == "auto_rodas5p";
  auto stepper = phase::makeStepper(
      autoRodas5p ? "auto" : method,
      autoRodas5p ? phase::MethodOptions{}.set("stiff", "rodas5p") : phase::MethodOptions{});
  const auto r = phase::integrate(*system, *stepper, 0.0, p.t1, options);
  StiffRow row{p.name, analytic ? "analytic" : "neither", method, rtol};
  row.wall = std::chrono::duration<double>(Clock::now() - start).count();
  row.ok = r.ok();
  row.steps = static_cast<long>(r.stats.steps);
  row.rejected = static_cast<long>(r.stats.rejected);
  row.f = static_cast<long>(r.stats.evaluations);
  row.jacobians = static_cast<long>(r.stats.jacobians);
  row.factorizations = static_cast<long>(r.stats.factorizations);
  std::vector<double> y(system->dimension());
  system->getState(y);
  row.error = worstRelative(y, p.reference);
  return row;
}

/// The fastest of three runs (the counts are the same each time).
template <class F>
StiffRow best(F run) {
  StiffRow row = run();
  for (int k = 0; k < 2; ++k)
    row.wall = std::min(row.wall, run().wall);
  return row;
}

void stiffTables(const char* dataPath) {
  std::FILE* data = std::fopen(dataPath, "w");
  if (data == nullptr) {
    std::fprintf(stderr, "phase_bench_stiff: cannot write %s\n", dataPath);
    std::exit(1);
  }
  std::fprintf(data, "%s\n", phase::bench::kStiffRowHeader);
  const std::vector<double> rtols{1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  for (const auto& p : problems()) {
    for (const bool analytic : {true, false}) {
      std::printf("\n### %s, %s\n\n", p.title.c_str(),
                  analytic ? "analytic Jacobian given to both" : "no Jacobian given to either");
      std::printf(
          "| rtol | solver | steps | rejected | f evals | Jacobians | LU | wall ms | worst rel. "
          "error |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      std::vector<StiffRow> block;
      for (double rtol : rtols) {
        std::vector<StiffRow> rows{best([&] { return runCvode(p, analytic, rtol); })};
        for (const std::string method :
             {"rodas4", "rodas5p", "radau5", "bdf", "auto", "auto_rodas5p", "rosenbrock23"}) {
          if (method == "rosenbrock23" && rtol < 1e-6) continue;  // order 2: too many steps
          rows.push_back(best([&] { return runPhase(p, analytic, method, rtol); }));
        }
        for (const StiffRow& r : rows) {
          std::printf("| %g | %s%s | %ld | %ld | %ld | %ld | %ld | %.3f | %.2e |\n", rtol,
                      r.solver == "cvode" ? "CVODE BDF (dense)" : r.solver.c_str(),
                      r.ok ? "" : " (FAILED)", r.steps, r.rejected, r.f, r.jacobians,
                      r.factorizations, 1e3 * r.wall, r.error);
          block.push_back(r);
        }
        std::fflush(stdout);
      }
      // Grouped by solver (stable: rtol order kept), so that each solver's points are one
      // unbroken line in gnuplot; one gnuplot index per problem and column.
      std::stable_sort(block.begin(), block.end(),
                       [](const StiffRow& a, const StiffRow& b) { return a.solver < b.solver; });
      for (const StiffRow& r : block)
        phase::bench::writeRow(data, r);
      std::fprintf(data, "\n\n");
    }
  }
  std::fclose(data);
}

const char* preconditionerName(phase::BaraffWitkinPreconditioner p) {
  switch (p) {
    case phase::BaraffWitkinPreconditioner::diagonal:
      return "diagonal";
    case phase::BaraffWitkinPreconditioner::blockDiagonal:
      return "block-Jacobi";
    case phase::BaraffWitkinPreconditioner::symmetricGaussSeidel:
      return "block SGS";
  }
  return "?";
}

void clothTable() {
  std::printf("\n### Cloth, baraff_witkin at h = 1/60 s\n\n");
  std::printf(
      "Patch: 1 m x 1 m, 0.5 kg, structural and shear springs 5000 N/m, bend 500 N/m, "
      "two top corners pinned (tests/support/cloth_patch.hpp), 60 steps (1 s) from the flat "
      "start, warm start on.\n\n");
  std::printf(
      "| grid | DOFs | springs | preconditioner | cgTolerance | wall s per simulated s | "
      "real-time factor | CG iterations per step (mean / max) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  using P = phase::BaraffWitkinPreconditioner;
  for (int n : {32, 64}) {
    for (double tolerance : {1e-6, 1e-3, 1e-2}) {
      for (P preconditioner : {P::blockDiagonal, P::symmetricGaussSeidel}) {
        auto cloth = phase::test::makeClothPatch({.n = n});
        std::size_t springs = 0;
        for (const auto& f : cloth->forces()) {
          if (const auto* s = dynamic_cast<const phase::Springs*>(f.get()))
            springs = s->springs().size();
        }
        phase::BaraffWitkinOptions options;
        options.cgTolerance = tolerance;
        options.preconditioner = preconditioner;
        phase::BaraffWitkin stepper(options);
        const double h = 1.0 / 60;
        const int steps = 60;
        long total = 0;
        int worst = 0;
        const auto start = Clock::now();
        for (int k = 0; k < steps; ++k) {
          stepper.step(*cloth, k * h, h);
          total += stepper.lastIterations();
          worst = std::max(worst, stepper.lastIterations());
        }
        const double wall = std::chrono::duration<double>(Clock::now() - start).count();
        const double perSecond = wall / (steps * h);
        std::printf("| %dx%d | %zu | %zu | %s | %g | %.3f | %.2fx | %.1f / %d |\n", n, n,
                    3 * cloth->particleCount(), springs, preconditionerName(preconditioner),
                    tolerance, perSecond, 1.0 / perSecond, static_cast<double>(total) / steps,
                    worst);
        std::fflush(stdout);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  stiffTables(argc > 1 ? argv[1] : "out/bench/stiff.dat");
  if (std::getenv("PHASE_BENCH_NO_CLOTH") == nullptr) clothTable();
  return 0;
}
