// Forces without a Jacobian are treated explicitly by the implicit methods (their share in f,
// not in the Jacobian); the aerodynamic drag's Jacobian against central differences; the
// particle system's pattern of df/dX is block-sparse, so differences are coloured.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/method_options.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/emitter.hpp"
#include "phase/particles/forces/aerodynamics.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/turbulence.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"

namespace phase {
namespace {

// A linear spring to the origin, F = -s x, that does not offer its Jacobian.
class PlainSpring final : public Force {
 public:
  explicit PlainSpring(double stiffness) : s_(stiffness) {}
  void accumulate(const ParticleState& state, double, ForceAccumulator& forces) const override {
    for (std::size_t i = 0; i < state.size(); ++i)
      forces.add(i, -s_ * state.position(i));
  }
  std::string_view name() const override { return "plain spring"; }

 private:
  double s_;
};

// df/dX by central differences of f, (f(X + d e_j) - f(X - d e_j)) / 2d.
Eigen::MatrixXd centralDifferences(const ParticleSystem& system, double t) {
  const std::size_t n = system.dimension();
  std::vector<double> X(n), plus(n), minus(n), fp(n), fm(n);
  system.getState(X);
  Eigen::MatrixXd J(n, n);
  for (std::size_t j = 0; j < n; ++j) {
    const double d = 1e-5 * std::max(1.0, std::abs(X[j]));
    plus = X;
    minus = X;
    plus[j] += d;
    minus[j] -= d;
    system.evaluateDerivatives(plus, t, fp);
    system.evaluateDerivatives(minus, t, fm);
    for (std::size_t i = 0; i < n; ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (fp[i] - fm[i]) / (2 * d);
  }
  return J;
}

Eigen::MatrixXd analytic(const ParticleSystem& system, double t) {
  std::vector<double> X(system.dimension()), f(system.dimension());
  system.getState(X);
  system.evaluateDerivatives(X, t, f);
  JacobianEvaluator evaluator(JacobianSource::automatic);
  Eigen::MatrixXd J(evaluator.evaluate(system, X, t, f));
  EXPECT_EQ(evaluator.source(), JacobianSource::analytic);
  EXPECT_EQ(evaluator.evaluations(), 0u);
  return J;
}

TEST(ExplicitForces, AForceWithoutAJacobianIsLeftOutOfItNotRefused) {
  ParticleSystem system;
  system.addParticle({.position = Vec3(0.3, -0.2, 0.5), .velocity = Vec3(1, 0, -1), .mass = 2});
  system.addForce(std::make_unique<ViscousDrag>(0.5));
  system.addForce(std::make_unique<PlainSpring>(40.0));
  EXPECT_TRUE(system.hasForceJacobians());
  ASSERT_EQ(system.explicitForces().size(), 1u);
  EXPECT_EQ(system.explicitForces()[0], "plain spring");
  // J has the drag (dv'/dv = -k/m) and the kinematics, not the spring's -s/m.
  const Eigen::MatrixXd J = analytic(system, 0.0);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 6);
  expected.topRightCorner(3, 3).setIdentity();
  expected.bottomRightCorner(3, 3) = -0.25 * Eigen::Matrix3d::Identity();
  EXPECT_LT((J - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ExplicitForces, BaraffWitkinTakesTheForceAtTheStartOfTheStep) {
  // (m + h k) dv = h (F_drag(v0) + F_spring(x0)): the spring explicit, the drag implicit.
  const double m = 2, k = 0.5, s = 40, h = 0.1;
  const Vec3 x0(0.3, -0.2, 0.5), v0(1, 0, -1);
  ParticleSystem system;
  system.addParticle({.position = x0, .velocity = v0, .mass = m});
  system.addForce(std::make_unique<ViscousDrag>(k));
  system.addForce(std::make_unique<PlainSpring>(s));
  auto stepper = makeStepper("baraff_witkin", MethodOptions().set("cg_tolerance", "1e-12"));
  stepper->step(system, 0.0, h);
  const Vec3 dv = h * (-k * v0 - s * x0) / (m + h * k);
  const Particle p = system.particle(0);
  EXPECT_LT((p.velocity - (v0 + dv)).norm(), 1e-12);
  EXPECT_LT((p.position - (x0 + h * (v0 + dv))).norm(), 1e-12);
}

TEST(ExplicitForces, AStiffForceWithoutAJacobianStillLimitsTheStep) {
  // Explicit treatment is symplectic Euler for that force, stable only for h omega < 2: at
  // h omega = 5 the spring left out of the Jacobian blows up, where the same spring with a
  // Jacobian (an anchor spring) stays bounded; the documented price of leaving one out.
  const double s = 1e4, h = 0.05;  // omega = 100 /s
  ParticleSystem without, with;
  for (ParticleSystem* system : {&without, &with})
    system->addParticle({.position = Vec3(1, 0, 0), .mass = 1});
  without.addForce(std::make_unique<PlainSpring>(s));
  with.addForce(std::make_unique<AnchorSpring>(0, Vec3::Zero(), s, 0.0, 0.0));
  for (ParticleSystem* system : {&without, &with}) {
    auto stepper = makeStepper("baraff_witkin", MethodOptions().set("cg_tolerance", "1e-12"));
    for (int k = 0; k < 10; ++k)
      stepper->step(*system, k * h, h);
  }
  EXPECT_GT(without.particle(0).position.norm(), 1e6);
  EXPECT_LT(with.particle(0).position.norm(), 1.0);
}

Aerodynamics::Coefficients dragOnly() {
  return {.density = 1.2, .drag = 1.3, .lift = 0};
}

// Four particles, two triangles, in a gusty wind, at a random moving state.
ParticleSystem sail(std::mt19937& rng, double lift) {
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleSystem system;
  for (int i = 0; i < 4; ++i) {
    system.addParticle({.position = Vec3(u(rng), u(rng), u(rng)),
                        .velocity = Vec3(u(rng), u(rng), u(rng)),
                        .mass = 0.1 + 0.05 * i});
  }
  WindField wind{
      .velocity = Vec3(4, 0.5, 1), .gustAmplitude = 0.6, .gustPeriod = 1.1, .gustWavelength = 2.5};
  Aerodynamics::Coefficients c = dragOnly();
  c.lift = lift;
  system.addForce(
      std::make_unique<Aerodynamics>(std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}}, wind, c));
  return system;
}

TEST(ExplicitForces, AerodynamicDragMatchesCentralDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const ParticleSystem system = sail(rng, 0.0);
    const double t = 0.37 * trial;
    const Eigen::MatrixXd J = analytic(system, t), reference = centralDifferences(system, t);
    const double scale = reference.bottomRows(3).cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 0.1);
    EXPECT_LT((J - reference).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, scale))
        << "trial " << trial << "\nanalytic\n"
        << J << "\ndifferences\n"
        << reference;
  }
}

TEST(ExplicitForces, TurbulenceMatchesCentralDifferences) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  ParticleSystem system;
  for (int i = 0; i < 5; ++i) {
    system.addParticle({.position = Vec3(u(rng), u(rng), u(rng)),
                        .velocity = Vec3(u(rng), u(rng), u(rng)),
                        .mass = 1e-3});
  }
  system.addForce(std::make_unique<Turbulence>(CurlNoise(0.5, 0.6), 0.005));
  EXPECT_TRUE(system.explicitForces().empty());
  const Eigen::MatrixXd J = analytic(system, 0.4), reference = centralDifferences(system, 0.4);
  const double scale = reference.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 1.0);
  EXPECT_LT((J - reference).cwiseAbs().maxCoeff(), 1e-7 * scale);
}

TEST(ExplicitForces, AerodynamicLiftIsLeftOutOfTheJacobian) {
  // With lift the Jacobian is the drag's alone: the same as without lift.
  std::mt19937 a(9), b(9);
  const ParticleSystem withLift = sail(a, 0.8), without = sail(b, 0.0);
  EXPECT_LT((analytic(withLift, 0.2) - analytic(without, 0.2)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(
      (centralDifferences(withLift, 0.2) - centralDifferences(without, 0.2)).cwiseAbs().maxCoeff(),
      1e-3);
}

TEST(ExplicitForces, AerodynamicDefiniteModeIsSymmetricNegativeSemidefinite) {
  std::mt19937 rng(10);
  const ParticleSystem system = sail(rng, 0.5);
  std::vector<double> X(system.dimension());
  system.getState(X);
  auto dFdx = system.forceJacobianPattern();
  auto dFdv = dFdx;
  system.forceJacobians(X, 0.3, dFdx, dFdv, ForceJacobianMode::definite);
  const Eigen::MatrixXd K(dFdx), D(dFdv);
  EXPECT_EQ(K.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(D);
  EXPECT_LT(eigen.eigenvalues().maxCoeff(), 1e-12);
  EXPECT_LT(eigen.eigenvalues().minCoeff(), -1e-6);  // not trivially zero
}

// Smoke's forces on n particles: none couples two, the pattern stays block-diagonal.
ParticleSystem smoke(std::size_t n) {
  ParticleSystem system;
  system.addForce(std::make_unique<Gravity>(Vec3(0, 2, 0), "buoyancy"));
  system.addForce(std::make_unique<ViscousDrag>(0.005));
  system.addForce(std::make_unique<Turbulence>(CurlNoise(0.5, 0.6), 0.005));
  std::mt19937 rng(static_cast<unsigned>(n));
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    system.addParticle({.position = Vec3(u(rng), u(rng), u(rng)),
                        .velocity = Vec3(u(rng), u(rng), u(rng)),
                        .mass = 1e-3});
  }
  return system;
}

TEST(ExplicitForces, SmokesPatternIsBlockSparseWhateverTheParticleCount) {
  for (const std::size_t n : {20u, 400u}) {
    const ParticleSystem system = smoke(n);
    ASSERT_EQ(system.particleCount(), n);
    const Eigen::SparseMatrix<double, Eigen::RowMajor> pattern = system.jacobianPattern();
    ASSERT_EQ(pattern.rows(), static_cast<Eigen::Index>(6 * n));
    Eigen::Index widest = 0;
    for (Eigen::Index r = 0; r < pattern.rows(); ++r)
      widest = std::max<Eigen::Index>(widest, pattern.row(r).nonZeros());
    EXPECT_EQ(widest, 6) << n << " particles";  // dv'/dx and dv'/dv of the particle itself
    // Coloured differences, when asked for, need a fixed handful of evaluations of f.
    std::vector<double> X(system.dimension()), f(system.dimension());
    system.getState(X);
    system.evaluateDerivatives(X, 0.0, f);
    JacobianEvaluator evaluator(JacobianSource::colouredDifferences);
    evaluator.evaluate(system, X, 0.0, f);
    EXPECT_EQ(evaluator.colours(), 6u) << n << " particles";  // x, v components of one particle
  }
}

TEST(ExplicitForces, ThePatternFollowsTheParticleCount) {
  // Emitting changes the dimension; the evaluator sets up again for the new pattern.
  ParticleSystem system = smoke(10);
  Emitter emitter({.rate = 1000, .lifetime = 3, .seed = 2});
  JacobianEvaluator evaluator(JacobianSource::colouredDifferences);
  for (int round = 0; round < 3; ++round) {
    std::vector<double> X(system.dimension()), f(system.dimension());
    system.getState(X);
    system.evaluateDerivatives(X, 0.0, f);
    const auto& J = evaluator.evaluate(system, X, 0.0, f);
    EXPECT_EQ(J.rows(), static_cast<Eigen::Index>(system.dimension()));
    EXPECT_LT((Eigen::MatrixXd(J) - centralDifferences(system, 0.0)).cwiseAbs().maxCoeff(), 1e-5);
    emitter.emit(system, 0.01 * round, 0.01 * (round + 1));
  }
}

}  // namespace
}  // namespace phase
