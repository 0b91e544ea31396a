#pragma once
// SUNDIALS CVODE (BDF, dense direct solver) on a phase::OdeSystem, for the stiff bench: with the
// system's analytic Jacobian (CVodeSetJacFn, through its JacobianProvider) or with CVODE's own
// dense difference quotients. Linked into the bench only, never into the library.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/SparseCore>
#include <chrono>
#include <span>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/ode_system.hpp"

namespace phase::bench {

struct CvodeResult {
  std::vector<double> y;  ///< at t1
  long steps = 0, rejected = 0, f = 0, jacobians = 0, setups = 0;
  double wall = 0;
  bool ok = true;
  int flag = 0;
  double tReached = 0;  ///< CVode's return value (< 0: failed; CV_CONV_FAILURE = -4, ...)
};

namespace detail {

struct CvodeUser {
  const OdeSystem* system;
  const JacobianProvider* provider;
  Eigen::SparseMatrix<double> J;  // the provider's pattern, filled by its jacobian()
};

inline int cvodeRhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  const auto& user = *static_cast<const CvodeUser*>(data);
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  user.system->evaluateDerivatives({N_VGetArrayPointer(y), n}, t, {N_VGetArrayPointer(ydot), n});
  return 0;
}

inline int cvodeJacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector,
                         N_Vector, N_Vector) {
  auto& user = *static_cast<CvodeUser*>(data);
  const auto n = static_cast<std::size_t>(N_VGetLength(y));
  user.provider->jacobian({N_VGetArrayPointer(y), n}, t, user.J);
  SUNMatZero(J);
  for (Eigen::Index c = 0; c < user.J.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(user.J, c); it; ++it)
      SM_ELEMENT_D(J, it.row(), c) = it.value();
  }
  return 0;
}

}  // namespace detail

/// CVODE BDF from `system`'s current state at t = 0 to t1, with the per-component atol.
/// analytic: CVodeSetJacFn with the system's JacobianProvider (which it must be).
inline CvodeResult runCvodeDense(OdeSystem& system, double t1, double rtol,
                                 const std::vector<double>& atolPerComponent, bool analytic) {
  using Clock = std::chrono::steady_clock;
  const auto n = static_cast<sunindextype>(system.dimension());
  detail::CvodeUser user{&system, dynamic_cast<const JacobianProvider*>(&system), {}};
  if (analytic) {
    user.J = user.provider->jacobianPattern();
    user.J.makeCompressed();
  }
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  N_Vector atol = N_VNew_Serial(n, ctx);
  std::vector<double> y0(system.dimension());
  system.getState(y0);
  for (sunindextype i = 0; i < n; ++i) {
    NV_Ith_S(y, i) = y0[static_cast<std::size_t>(i)];
    NV_Ith_S(atol, i) = atolPerComponent[static_cast<std::size_t>(i)];
  }
  CvodeResult r;
  const auto start = Clock::now();
  void* mem = CVodeCreate(CV_BDF, ctx);
  CVodeInit(mem, detail::cvodeRhs, 0.0, y);
  CVodeSetUserData(mem, &user);
  CVodeSVtolerances(mem, rtol, atol);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  SUNLinearSolver solver = SUNLinSol_Dense(y, A, ctx);
  CVodeSetLinearSolver(mem, solver, A);
  if (analytic) CVodeSetJacFn(mem, detail::cvodeJacobian);
  CVodeSetMaxNumSteps(mem, 1'000'000);
  sunrealtype t = 0;
  r.flag = CVode(mem, t1, y, &t, CV_NORMAL);
  r.ok = r.flag >= 0;
  r.tReached = t;
  r.wall = std::chrono::duration<double>(Clock::now() - start).count();
  long fJ = 0;
  CVodeGetNumSteps(mem, &r.steps);
  CVodeGetNumRhsEvals(mem, &r.f);
  CVodeGetNumLinRhsEvals(mem, &fJ);
  CVodeGetNumJacEvals(mem, &r.jacobians);
  CVodeGetNumLinSolvSetups(mem, &r.setups);
  CVodeGetNumErrTestFails(mem, &r.rejected);
  r.f += fJ;  // the difference quotients' evaluations
  r.y.resize(system.dimension());
  for (sunindextype i = 0; i < n; ++i)
    r.y[static_cast<std::size_t>(i)] = NV_Ith_S(y, i);
  CVodeFree(&mem);
  SUNLinSolFree(solver);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
  return r;
}

}  // namespace phase::bench
