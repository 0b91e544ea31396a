#pragma once
/// \file
/// Symplectic splitting methods for second-order systems (see second_order_system.hpp): a step
/// is a sequence of kicks v += d_i h a(q, v, t) and drifts q += c_i h v, given as data. A new
/// composition is one entry in symplecticMethods().

#include <span>
#include <string>
#include <vector>

#include "phase/ode/stepper.hpp"

namespace phase {

/// kick(d_0) drift(c_0) kick(d_1) drift(c_1) ... drift(c_{s-1}) kick(d_s): `kick` has one
/// coefficient more than `drift`; zero kicks are skipped.
struct SplittingMethod {
  std::string name;
  int order = 0;
  std::vector<double> kick;   ///< d_i, summing to 1
  std::vector<double> drift;  ///< c_i, summing to 1
  std::string description;
};

/// symplectic_euler, verlet and forest_ruth (Yoshida's 4th-order triple jump).
const std::vector<SplittingMethod>& symplecticMethods();

/// Runs a SplittingMethod on a system that implements SecondOrderSystem. Exactly symplectic,
/// and of the method's order, when a does not depend on v; velocity-dependent terms (drag,
/// spring damping) are taken at the velocity of the moment of each kick, which keeps the
/// method explicit but makes those terms first-order accurate.
class SymplecticStepper final : public Stepper {
 public:
  /// The method must outlive the stepper (the built-in ones live for the whole program).
  explicit SymplecticStepper(const SplittingMethod& method);

  /// Throws std::invalid_argument naming the method when `system` is not a SecondOrderSystem.
  void step(OdeSystem& system, double t, double h) override;
  std::string_view name() const override { return method_.name; }
  int order() const override { return method_.order; }

 private:
  const SplittingMethod& method_;
  std::vector<double> x_;  // the state
  std::vector<double> f_;  // f(x), read for the accelerations
};

}  // namespace phase
