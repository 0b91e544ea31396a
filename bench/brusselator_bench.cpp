// The 2-D Brusselator (tests/support/brusselator.hpp) at N = 32 (2,048 equations) and N = 128
// (32,768) to t = 1.5: bdf with sparse LU (analytic Jacobian and coloured differences), bdf with
// matrix-free GMRES (with the system's block-diagonal preconditioner and without), radau5 and
// rodas5p (sparse LU, analytic Jacobian). Prints a markdown table: wall time, steps, f
// evaluations, Jacobians, factorisations (preconditioner set-ups for gmres), linear iterations
// and the error: at N = 32 against tests/data/brusselator32.txt (SciPy's Radau at 1e-12), at
// N = 128 against bdf + gmres at rtol 1e-10 (phase itself: a consistency check only).
//
// Runs on one thread (phase::setThreads(1)).
// PHASE_BENCH_KRYLOV_ONLY=1: the gmres rows only; PHASE_BENCH_ALPHA=0.1: another diffusion
// coefficient (gmres rows only, against bdf + gmres at 1e-10).
// SUNDIALS CVODE (BDF + SPGMR, matrix-free, with and without the same preconditioners; linked
// here only) beside them; its "factorisations" column is its preconditioner set-ups.
// Usage: phase_bench_brusselator [rtol ...]   (default 1e-4 1e-6 1e-8). At N = 128 the direct
// solvers run at the first rtol only (Eigen's SparseLU takes about 5 s per factorisation there);
// PHASE_BENCH_QUICK=1 leaves radau5 and rodas5p out at N = 128; PHASE_BENCH_N=32 (or 128) runs
// one size. CVODE runs only at rtol >= 1e-10; phase at every rtol given.
// PHASE_BENCH_DATA=FILE also writes every row to FILE (bench/stiff_rows.hpp) for
// phase_stiff_verdict, as problem brusselator32 / brusselator128 in three columns: neither (no
// Jacobian, no preconditioner; coloured differences use only the pattern), preconditioned (the
// system's preconditioners, given to both codes) and analytic (the system offers J as well:
// CVODE's SPGMR gets the analytic J v, since Debian's SUNDIALS is built without KLU, its sparse
// direct solver; every phase row counts there, those that leave J unused included).
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/ode/method_options.hpp"
#include "phase/ode/threads.hpp"
#include "stiff_rows.hpp"
#include "support/brusselator.hpp"

namespace {

constexpr double kEnd = 1.5;

std::vector<double> readReference32() {
  std::ifstream in(std::string(PHASE_REFERENCE_DIR) + "/brusselator32.txt");
  std::string line;
  std::vector<double> numbers;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') numbers.push_back(std::stod(line));
  }
  if (numbers.size() < 2) return {};
  return {numbers.begin() + 2, numbers.end()};
}

struct Config {
  const char* id;      // the data file's solver name
  const char* column;  // the data file's column
  const char* label;
  const char* method;
  bool analytic;
  phase::MethodOptions options;
  phase::test::BrusselatorPreconditioner preconditioner =
      phase::test::BrusselatorPreconditioner::blockDiagonal;
};

double gAlpha = 0.002;

struct Result {
  phase::IntegrateResult result;
  std::vector<double> X;
  double wall = 0;
};

Result run(int N, const Config& c, double rtol) {
  phase::test::Brusselator2D system(N, c.analytic, gAlpha, c.preconditioner);
  phase::MethodOptions options = c.options;
  options.set("jacobian", c.analytic ? "analytic" : "coloured_differences");
  auto stepper = phase::makeStepper(c.method, options);
  phase::IntegrateOptions o;
  o.rtol = o.atol = rtol;
  o.maxSteps = 1'000'000;
  Result r;
  const auto start = std::chrono::steady_clock::now();
  r.result = phase::integrate(system, *stepper, 0.0, kEnd, o);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.X.resize(system.dimension());
  system.getState(r.X);
  return r;
}

// SUNDIALS CVODE (BDF) with its SPGMR: matrix-free (its own difference quotients J v), or with
// the analytic J v (CVodeSetJacTimes: J evaluated at each Jacobian-times-vector set-up, the
// product of the system's own sparse J); without a preconditioner or with the Brusselator's
// (left: CVODE's SPGMR supports it either side).
struct CvodeData {
  const phase::test::Brusselator2D* system;
  Eigen::SparseMatrix<double> J;  // at the last J v set-up (analytic J v only)
};
const phase::test::Brusselator2D& systemOf(void* data) {
  return *static_cast<const CvodeData*>(data)->system;
}
int cvodeRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  systemOf(data).evaluateDerivatives({N_VGetArrayPointer(y), n}, t, {N_VGetArrayPointer(ydot), n});
  return 0;
}
int cvodePrecSetup(sunrealtype t, N_Vector y, N_Vector, sunbooleantype, sunbooleantype* jcur,
                   sunrealtype gamma, void* data) {
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  *jcur = SUNTRUE;
  return systemOf(data).setupPreconditioner({N_VGetArrayPointer(y), n}, t, gamma) ? 0 : 1;
}
int cvodePrecSolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype,
                   sunrealtype, int, void* data) {
  const auto n = static_cast<std::size_t>(N_VGetLength(r));
  systemOf(data).applyPreconditioner({N_VGetArrayPointer(r), n}, {N_VGetArrayPointer(z), n});
  return 0;
}
int cvodeJacTimesSetup(sunrealtype t, N_Vector y, N_Vector, void* data) {
  auto& d = *static_cast<CvodeData*>(data);
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  d.system->jacobian({N_VGetArrayPointer(y), n}, t, d.J);
  return 0;
}
int cvodeJacTimes(N_Vector v, N_Vector Jv, sunrealtype, N_Vector, N_Vector, void* data, N_Vector) {
  const auto& d = *static_cast<const CvodeData*>(data);
  const auto n = static_cast<Eigen::Index>(N_VGetLength(v));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(Jv), n) =
      d.J * Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(v), n);
  return 0;
}

struct CvodeRow {
  long steps = 0, rejected = 0, f = 0, setups = 0, iterations = 0;
  double wall = 0;
  std::vector<double> X;
  bool ok = true;
};

CvodeRow runCvode(int N, double rtol, bool preconditioned,
                  phase::test::BrusselatorPreconditioner kind, bool analyticJv = false) {
  phase::test::Brusselator2D system(N, analyticJv, gAlpha, kind);
  CvodeData data{&system, system.jacobianPattern()};
  const auto n = static_cast<sunindextype>(system.dimension());
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  system.getState({N_VGetArrayPointer(y), static_cast<std::size_t>(n)});
  CvodeRow row;
  const auto start = std::chrono::steady_clock::now();
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, cvodeRhs, 0.0, y);
  CVodeSetUserData(mem, &data);
  CVodeSStolerances(mem, rtol, rtol);
  SUNLinearSolver solver =
      SUNLinSol_SPGMR(y, preconditioned ? SUN_PREC_LEFT : SUN_PREC_NONE, 20, ctx);
  CVodeSetLinearSolver(mem, solver, nullptr);
  if (preconditioned) CVodeSetPreconditioner(mem, cvodePrecSetup, cvodePrecSolve);
  if (analyticJv) CVodeSetJacTimes(mem, cvodeJacTimesSetup, cvodeJacTimes);
  CVodeSetMaxNumSteps(mem, 1'000'000);
  sunrealtype t = 0;
  row.ok = CVode(mem, kEnd, y, &t, CV_NORMAL) >= 0;
  row.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long f = 0, fJ = 0, setups = 0, fails = 0, iterations = 0;
  CVodeGetNumSteps(mem, &row.steps);
  CVodeGetNumRhsEvals(mem, &f);
  CVodeGetNumLinRhsEvals(mem, &fJ);
  CVodeGetNumPrecEvals(mem, &setups);
  CVodeGetNumErrTestFails(mem, &fails);
  CVodeGetNumLinIters(mem, &iterations);
  row.f = f + fJ;
  row.setups = setups;
  row.rejected = fails;
  row.iterations = iterations;
  row.X.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
  CVodeFree(&mem);
  SUNLinSolFree(solver);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return row;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return NAN;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> rtols;
  for (int i = 1; i < argc; ++i)
    rtols.push_back(std::atof(argv[i]));
  if (rtols.empty()) rtols = {1e-4, 1e-6, 1e-8};
  const bool quick = std::getenv("PHASE_BENCH_QUICK") != nullptr;
  const bool krylovOnly = std::getenv("PHASE_BENCH_KRYLOV_ONLY") != nullptr;
  if (const char* alpha = std::getenv("PHASE_BENCH_ALPHA")) gAlpha = std::atof(alpha);
  // One thread: on a shared machine OpenMP's barriers in phase's vector loops (allFinite, ...)
  // spun for 89 % of the time of bdf + gmres at N = 128 (perf) and made the timings meaningless.
  phase::setThreads(1);
  std::FILE* data = nullptr;
  if (const char* path = std::getenv("PHASE_BENCH_DATA")) {
    data = std::fopen(path, "w");
    if (data == nullptr) {
      std::fprintf(stderr, "phase_bench_brusselator: cannot write %s\n", path);
      return 1;
    }
    std::fprintf(data, "%s\n", phase::bench::kStiffRowHeader);
  }
  auto write = [data](int N, const char* column, const char* solver, double rtol, long steps,
                      long rejected, long f, long jacobians, long factorizations, double wall,
                      double error, bool ok) {
    if (data == nullptr) return;
    phase::bench::writeRow(data, {"brusselator" + std::to_string(N), column, solver, rtol, steps,
                                  rejected, f, jacobians, factorizations, wall, error, ok});
    std::fflush(data);
  };
  const phase::MethodOptions sparse = phase::MethodOptions{}.set("linear_solver", "sparse_lu");
  const std::vector<Config> configs = {
      {"bdf_lu", "analytic", "bdf, sparse LU, analytic J", "bdf", true, sparse},
      {"bdf_lu_coloured", "neither", "bdf, sparse LU, coloured differences", "bdf", false, sparse},
      {"bdf_gmres_bd", "preconditioned", "bdf, gmres, block-diagonal preconditioner", "bdf", false,
       phase::MethodOptions{}.set("linear_solver", "gmres")},
      {"bdf_gmres", "neither", "bdf, gmres, no preconditioner", "bdf", false,
       phase::MethodOptions{}.set("linear_solver", "gmres").set("preconditioner", "none")},
      {"bdf_gmres_gs", "preconditioned", "bdf, gmres, symmetric block Gauss-Seidel preconditioner",
       "bdf", false, phase::MethodOptions{}.set("linear_solver", "gmres"),
       phase::test::BrusselatorPreconditioner::symmetricGaussSeidel},
      {"rodas5p_lu", "analytic", "rodas5p, sparse LU, analytic J", "rodas5p", true, sparse},
      {"radau5_lu", "analytic", "radau5, sparse LU, analytic J", "radau5", true, sparse},
  };
  // PHASE_BENCH_N=32 or 128: that size only.
  const int onlyN = std::getenv("PHASE_BENCH_N") ? std::atoi(std::getenv("PHASE_BENCH_N")) : 0;
  for (const int N : {32, 128}) {
    if (onlyN != 0 && N != onlyN) continue;
    std::vector<double> reference;
    const char* referenceName = "SciPy Radau 1e-12";
    if (N == 32 && gAlpha == 0.002) {
      reference = readReference32();
    } else {
      const Config gmres{"",
                         "",
                         "",
                         "bdf",
                         false,
                         phase::MethodOptions{}.set("linear_solver", "gmres"),
                         phase::test::BrusselatorPreconditioner::symmetricGaussSeidel};
      reference = run(N, gmres, 1e-10).X;
      referenceName = "phase bdf+gmres (Gauss-Seidel) 1e-10";
    }
    std::printf(
        "\n### N = %d (%d equations), alpha = %g, t = %.1f, error: max |X - X_ref| against %s\n\n",
        N, 2 * N * N, gAlpha, kEnd, referenceName);
    std::printf(
        "| method | rtol = atol | wall [s] | steps | rejected | f evals | Jacobians | "
        "factorisations | linear iterations | error |\n|---|---:|---:|---:|---:|---:|---:|---:|"
        "---:|---:|\n");
    for (const double rtol : rtols) {
      struct CvodeConfig {
        const char* label;
        const char* id;
        const char* column;
        bool preconditioned, analyticJv;
        phase::test::BrusselatorPreconditioner kind;
      };
      using Kind = phase::test::BrusselatorPreconditioner;
      const CvodeConfig cvodeConfigs[] = {
          {"CVODE BDF, SPGMR, no preconditioner", "cvode_spgmr", "neither", false, false,
           Kind::blockDiagonal},
          {"CVODE BDF, SPGMR, block-diagonal preconditioner", "cvode_spgmr_bd", "preconditioned",
           true, false, Kind::blockDiagonal},
          {"CVODE BDF, SPGMR, symmetric block Gauss-Seidel preconditioner", "cvode_spgmr_gs",
           "preconditioned", true, false, Kind::symmetricGaussSeidel},
          {"CVODE BDF, SPGMR, analytic J v, no preconditioner", "cvode_spgmr_jv", "analytic", false,
           true, Kind::blockDiagonal},
          {"CVODE BDF, SPGMR, analytic J v, block-diagonal preconditioner", "cvode_spgmr_jv_bd",
           "analytic", true, true, Kind::blockDiagonal},
          {"CVODE BDF, SPGMR, analytic J v, symmetric block Gauss-Seidel preconditioner",
           "cvode_spgmr_jv_gs", "analytic", true, true, Kind::symmetricGaussSeidel}};
      for (const CvodeConfig& c : cvodeConfigs) {
        if (krylovOnly && c.analyticJv) continue;
        // The peer runs at the rtols (down to 1e-10); phase may be run tighter as well,
        // so that its curve reaches the error CVODE reaches at 1e-10 (bdf ends about 2 times
        // above CVODE's error at equal rtol here).
        if (rtol < 0.999e-10) continue;  // the analytic column is the direct solvers'
        const CvodeRow r = runCvode(N, rtol, c.preconditioned, c.kind, c.analyticJv);
        std::printf("| %s | %.0e | %.3f | %ld | %ld | %ld | 0 | %ld | %ld | %.2e%s |\n", c.label,
                    rtol, r.wall, r.steps, r.rejected, r.f, r.setups, r.iterations,
                    maxDifference(r.X, reference), r.ok ? "" : " (failed)");
        write(N, c.column, c.id, rtol, r.steps, r.rejected, r.f, 0, r.setups, r.wall,
              maxDifference(r.X, reference), r.ok);
        std::fflush(stdout);
      }
    }
    // At N = 128, gmres at every rtol first, then the (slow) direct solvers.
    for (int pass = 0; pass < 2; ++pass) {
      for (const double rtol : rtols) {
        for (const Config& c : configs) {
          const bool direct = c.options.values.at("linear_solver") != "gmres";
          if (N == 32 && pass == 1) continue;
          if ((krylovOnly || gAlpha != 0.002) && direct) continue;
          if (N == 128 && (direct != (pass == 1) || (direct && rtol != rtols.front()))) continue;
          if (N == 128 && quick && std::string(c.method) != "bdf") continue;
          const Result r = run(N, c, rtol);
          const auto& s = r.result.stats;
          std::printf("| %s | %.0e | %.3f | %llu | %llu | %llu | %llu | %llu | %llu | %.2e%s |\n",
                      c.label, rtol, r.wall, static_cast<unsigned long long>(s.steps),
                      static_cast<unsigned long long>(s.rejected),
                      static_cast<unsigned long long>(s.evaluations),
                      static_cast<unsigned long long>(s.jacobians),
                      static_cast<unsigned long long>(s.factorizations),
                      static_cast<unsigned long long>(s.linearIterations),
                      maxDifference(r.X, reference), r.result.ok() ? "" : " (failed)");
          // The analytic column is the system that offers everything (J, pattern and
          // preconditioner): every phase row counts there too, those that leave J unused
          // included, as CVODE's rows with the analytic J v may use the preconditioner.
          const bool alsoAnalytic = std::string(c.column) != "analytic";
          for (int copy = 0; copy < (alsoAnalytic ? 2 : 1); ++copy) {
            write(N, copy == 0 ? c.column : "analytic", c.id, rtol, static_cast<long>(s.steps),
                  static_cast<long>(s.rejected), static_cast<long>(s.evaluations),
                  static_cast<long>(s.jacobians), static_cast<long>(s.factorizations), r.wall,
                  maxDifference(r.X, reference), r.result.ok());
          }
          std::fflush(stdout);
        }
      }
    }
  }
  if (data != nullptr) std::fclose(data);
  return 0;
}
