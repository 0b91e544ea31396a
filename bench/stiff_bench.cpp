// Stiff problems side by side in one binary: SUNDIALS CVODE (BDF, dense direct solver) against
// phase's bdf and Rosenbrock methods on Robertson (to t = 1e11) and HIRES at rtol 1e-4, 1e-6, 1e-8,
// then the Baraff-Witkin cloth step at 32x32 and 64x64. Prints markdown tables.
//
// phase's Rosenbrock methods run through phase::integrate (the library's adaptive driver:
// PI controller, automatic first step, per-component atol). SUNDIALS is linked here only,
// never into the library.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "../tests/ode/stiff_problems.hpp"
#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/integrate.hpp"
#include "support/cloth_patch.hpp"
#include "support/reference.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Row {
  std::string solver;
  long steps = 0, rejected = 0, f = 0, jacobians = 0, factorizations = 0;
  double wall = 0, error = 0;
};

double worstRelative(const std::vector<double>& y, const std::vector<double>& reference) {
  double worst = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::abs(y[i] - reference[i]) / std::abs(reference[i]));
  return worst;
}

struct Problem {
  std::string name;
  double t1;
  std::vector<double> y0, reference;
  std::function<std::vector<double>(double)> atol;  // per component, for an rtol
  std::function<std::unique_ptr<phase::OdeSystem>()> make;
  bool analyticJacobian;
};

int cvodeRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  const auto& system = *static_cast<const phase::OdeSystem*>(data);
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  system.evaluateDerivatives({N_VGetArrayPointer(y), n}, t, {N_VGetArrayPointer(ydot), n});
  return 0;
}

int cvodeRobertsonJacobian(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void*, N_Vector,
                           N_Vector, N_Vector) {
  const double* v = N_VGetArrayPointer(y);
  SM_ELEMENT_D(J, 0, 0) = -0.04;
  SM_ELEMENT_D(J, 0, 1) = 1e4 * v[2];
  SM_ELEMENT_D(J, 0, 2) = 1e4 * v[1];
  SM_ELEMENT_D(J, 2, 0) = 0;
  SM_ELEMENT_D(J, 2, 1) = 6e7 * v[1];
  SM_ELEMENT_D(J, 2, 2) = 0;
  for (int c = 0; c < 3; ++c)
    SM_ELEMENT_D(J, 1, c) = -SM_ELEMENT_D(J, 0, c) - SM_ELEMENT_D(J, 2, c);
  return 0;
}

Row runCvode(const Problem& p, double rtol) {
  auto system = p.make();
  const auto n = static_cast<sunindextype>(p.y0.size());
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  N_Vector atol = N_VNew_Serial(n, ctx);
  const auto a = p.atol(rtol);
  for (sunindextype i = 0; i < n; ++i) {
    NV_Ith_S(y, i) = p.y0[static_cast<std::size_t>(i)];
    NV_Ith_S(atol, i) = a[static_cast<std::size_t>(i)];
  }
  const auto start = Clock::now();
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, cvodeRhs, 0.0, y);
  CVodeSetUserData(mem, system.get());
  CVodeSVtolerances(mem, rtol, atol);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver solver = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, solver, A);
  if (p.analyticJacobian) CVodeSetJacFn(mem, cvodeRobertsonJacobian);
  CVodeSetMaxNumSteps(mem, 1'000'000);
  sunrealtype t = 0;
  CVode(mem, p.t1, y, &t, CV_NORMAL);
  Row row{"CVODE BDF (dense)"};
  row.wall = std::chrono::duration<double>(Clock::now() - start).count();
  long steps, f, fJ, jac, setups, fails;
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &f);
  CVodeGetNumLinRhsEvals(mem, &fJ);
  CVodeGetNumJacEvals(mem, &jac);
  CVodeGetNumLinSolvSetups(mem, &setups);
  CVodeGetNumErrTestFails(mem, &fails);
  row.steps = steps;
  row.rejected = fails;
  row.f = f + fJ;
  row.jacobians = jac;
  row.factorizations = setups;
  std::vector<double> result(p.y0.size());
  for (sunindextype i = 0; i < n; ++i)
    result[static_cast<std::size_t>(i)] = NV_Ith_S(y, i);
  row.error = worstRelative(result, p.reference);
  CVodeFree(&mem);
  SUNLinSolFree(solver);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
  return row;
}

Row runPhase(const Problem& p, const std::string& method, double rtol) {
  auto system = p.make();
  phase::IntegrateOptions options;
  options.method = method;
  options.rtol = rtol;
  options.atolPerComponent = p.atol(rtol);
  const auto start = Clock::now();
  const auto r = phase::integrate(*system, 0.0, p.t1, options);
  Row row{"phase " + method + (r.ok() ? "" : " (FAILED)")};
  row.wall = std::chrono::duration<double>(Clock::now() - start).count();
  row.steps = static_cast<long>(r.stats.steps);
  row.rejected = static_cast<long>(r.stats.rejected);
  row.f = static_cast<long>(r.stats.evaluations);
  row.jacobians = static_cast<long>(r.stats.jacobians);
  row.factorizations = static_cast<long>(r.stats.factorizations);
  std::vector<double> y(p.y0.size());
  system->getState(y);
  row.error = worstRelative(y, p.reference);
  return row;
}

/// The fastest of three runs (the counts are the same each time).
template <class F>
Row best(F run) {
  Row row = run();
  for (int k = 0; k < 2; ++k) {
    Row again = run();
    row.wall = std::min(row.wall, again.wall);
  }
  return row;
}

void stiffTables() {
  std::vector<Problem> problems{
      {"Robertson (t = 1e11)",
       1e11,
       {1, 0, 0},
       phase::test::referenceArray({"robertson", "y_end"}),
       [](double rtol) {
         return std::vector<double>{rtol * 1e-10, rtol * 1e-16, rtol * 1e-4};
       },
       [] { return std::make_unique<phase::test::Robertson>(); },
       true},
      {"HIRES (t = 321.8122)",
       321.8122,
       {1, 0, 0, 0, 0, 0, 0, 0.0057},
       phase::test::referenceArray({"hires", "y_end"}),
       [](double rtol) { return std::vector<double>(8, rtol * 1e-4); },
       [] {
         return std::unique_ptr<phase::OdeSystem>(
             new decltype(phase::test::hires())(phase::test::hires()));
       },
       false},
  };
  for (const auto& p : problems) {
    std::printf("\n### %s\n\n", p.name.c_str());
    std::printf(
        "| rtol | solver | steps | rejected | f evals | Jacobians | LU | wall ms | worst rel. "
        "error |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (double rtol : {1e-4, 1e-6, 1e-8}) {
      std::vector<Row> rows{best([&] { return runCvode(p, rtol); })};
      for (const std::string method : {"bdf", "rodas4", "rosenbrock23"}) {
        if (method == "rosenbrock23" && rtol < 1e-6) continue;
        rows.push_back(best([&] { return runPhase(p, method, rtol); }));
      }
      for (const Row& r : rows) {
        std::printf("| %g | %s | %ld | %ld | %ld | %ld | %ld | %.3f | %.2e |\n", rtol,
                    r.solver.c_str(), r.steps, r.rejected, r.f, r.jacobians, r.factorizations,
                    1e3 * r.wall, r.error);
      }
    }
  }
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

int main() {
  stiffTables();
  clothTable();
  return 0;
}
