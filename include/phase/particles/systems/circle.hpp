#pragma once
/// \file
/// The lecture's first test system: f(x, y, z) = (-y, x, 0). Its exact solution turns the
/// initial point around the z axis, X(t) = (r cos t, r sin t, z0) from (r, 0, z0), so any
/// drift off the circle is the integrator's error (forward Euler spirals out by sqrt(1 + h^2)
/// per step).

#include "phase/particles/physical_system.hpp"

namespace phase {

class CircleSystem final : public PhysicalSystem {
 public:
  /// Starts at (radius, 0, 0); radius > 0.
  explicit CircleSystem(double radius = 1);

  std::size_t dimension() const override { return 3; }
  void getState(std::span<double> X) const override;
  void setState(std::span<const double> X) override;
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override;
  /// The conserved quantity (x^2 + y^2)/2 read as a harmonic oscillator's energy: y^2/2 as
  /// kinetic, x^2/2 as potential.
  Energy energy(std::span<const double> X) const override;
  bool exactState(double t, std::span<double> X) const override;

 private:
  double radius_;
  double state_[3];
};

}  // namespace phase
