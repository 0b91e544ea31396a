#pragma once
// Private to src/ode: the settings several families share, declared and read once.
//   controller, beta, safety, min_factor, max_factor   every error-controlled method
//   jacobian, linear_solver                             implicit and Rosenbrock methods
#include <vector>

#include "option_reader.hpp"
#include "phase/ode/controller.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"

namespace phase::detail {

inline constexpr std::array<Choice<ControllerKind>, 4> kControllerKinds = {
    {{"i", ControllerKind::i},
     {"pi", ControllerKind::pi},
     {"pid", ControllerKind::pid},
     {"gustafsson", ControllerKind::gustafsson}}};

inline constexpr std::array<Choice<JacobianSource>, 5> kJacobianSources = {
    {{"automatic", JacobianSource::automatic},
     {"analytic", JacobianSource::analytic},
     {"coloured_differences", JacobianSource::colouredDifferences},
     {"dense_differences", JacobianSource::denseDifferences},
     {"definite", JacobianSource::definite}}};

inline constexpr std::array<Choice<LinearSolverKind>, 5> kLinearSolvers = {
    {{"automatic", LinearSolverKind::automatic},
     {"dense_lu", LinearSolverKind::denseLU},
     {"sparse_lu", LinearSolverKind::sparseLU},
     {"cg_diagonal", LinearSolverKind::conjugateGradientDiagonal},
     {"cg_incomplete_cholesky", LinearSolverKind::conjugateGradientIncompleteCholesky}}};

/// kLinearSolvers and matrix-free GMRES (bdf only).
inline constexpr std::array<Choice<LinearSolverKind>, 6> kKrylovLinearSolvers = {
    {{"automatic", LinearSolverKind::automatic},
     {"dense_lu", LinearSolverKind::denseLU},
     {"sparse_lu", LinearSolverKind::sparseLU},
     {"cg_diagonal", LinearSolverKind::conjugateGradientDiagonal},
     {"cg_incomplete_cholesky", LinearSolverKind::conjugateGradientIncompleteCholesky},
     {"gmres", LinearSolverKind::gmres}}};

inline constexpr std::array<Choice<bool>, 2> kPreconditioners = {
    {{"system", true}, {"none", false}}};

/// The step-size controller's settings, with this method's own as defaults.
std::vector<MethodOptionSpec> controllerOptionSpecs(const ControllerSettings& defaults);
ControllerSettings readController(const OptionReader& r, ControllerSettings defaults);

/// Where the Jacobian comes from and how the iteration matrix is solved. `krylov`: the method
/// offers matrix-free GMRES too (linear_solver = gmres and its krylov_* settings; bdf).
std::vector<MethodOptionSpec> linearAlgebraOptionSpecs(JacobianSource jacobian,
                                                       const LinearSolverOptions& linear,
                                                       bool krylov = false);
void readLinearAlgebra(const OptionReader& r, JacobianSource& jacobian, LinearSolverOptions& linear,
                       bool krylov = false);

/// `a` followed by `b`.
std::vector<MethodOptionSpec> joined(std::vector<MethodOptionSpec> a,
                                     const std::vector<MethodOptionSpec>& b);

}  // namespace phase::detail
