#pragma once
#include <vector>

#include "phase/particles/force.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/wind_field.hpp"

namespace phase {

/// Air drag and lift on a triangle mesh (a flag, a sail), two-sided: for each triangle of area
/// A and unit normal n turned to face the relative air velocity u = v_triangle - w(x, t),
///   drag = -1/2 rho |u|^2 A C_d cos(a) u/|u|,
///   lift = -1/2 rho |u|^2 A C_l cos(a) sin(a) l,  l the unit part of n across u,
/// with cos(a) = n . u/|u|; each corner takes a third. (Modelled on the two-sided
/// aerodynamic model of Bullet's soft bodies.)
///
/// Its Jacobian covers the drag, which is -1/2 rho C_d (a . u) u with a = A n the triangle's
/// area vector: dF/dv exactly, and in exact mode dF/dx too (through a and through the wind's
/// gradient at the centre). The lift is left out: implicit methods treat it explicitly.
class Aerodynamics final : public Force {
 public:
  struct Coefficients {
    double density = 1.2;  ///< kg/m^3 of the air (> 0)
    double drag = 1.0;     ///< C_d (>= 0)
    double lift = 0.5;     ///< C_l (>= 0)
  };
  Aerodynamics(std::vector<Triangle> triangles, const WindField& wind, const Coefficients& c);
  Aerodynamics(std::vector<Triangle> triangles, const WindField& wind)
      : Aerodynamics(std::move(triangles), wind, Coefficients{}) {}

  void accumulate(const ParticleState& state, double t, ForceAccumulator& forces) const override;
  void checkIndices(std::size_t particleCount) const override;
  void particlesRemoved(std::span<const std::size_t> newIndex) override;
  std::string_view name() const override { return "aerodynamics"; }

  /// The drag's Jacobian (see the class comment). In definite mode only dF/dv, and only its
  /// symmetric part -1/2 rho C_d (a . u) I / 9 per pair of corners, which is negative
  /// semi-definite.
  bool hasJacobian() const override { return true; }
  void addJacobian(const ParticleState& state, double t, ForceJacobian& jacobian) const override;
  /// The three corners of every triangle.
  void addJacobianCouplings(
      std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) const override;

  /// Wind on or off (the viewer's switch): off, the air is still.
  void setWindEnabled(bool on) { windEnabled_ = on; }
  bool windEnabled() const { return windEnabled_; }
  const WindField& wind() const { return wind_; }

 private:
  std::vector<Triangle> triangles_;
  WindField wind_;
  Coefficients c_;
  bool windEnabled_ = true;
};

}  // namespace phase
