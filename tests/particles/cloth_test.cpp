#include <gtest/gtest.h>

#include "phase/particles/forces/aerodynamics.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/systems/cloth.hpp"

namespace phase {
namespace {

TEST(Cloth, GridSpringsAndTriangles) {
  ParticleSystem system;
  ClothOptions o;
  o.columns = 5;
  o.rows = 4;
  addCloth(system, o);
  EXPECT_EQ(system.particleCount(), 20u);
  const auto* springs = dynamic_cast<const Springs*>(system.forces().at(0).get());
  ASSERT_NE(springs, nullptr);
  // structural: rows (c-1) + columns (r-1); shear: 2 (c-1)(r-1); flex: r (c-2) + c (r-2).
  const std::size_t structural = 4 * 4 + 5 * 3, shear = 2 * 4 * 3, flex = 4 * 3 + 5 * 2;
  EXPECT_EQ(springs->springs().size(), structural + shear + flex);
  EXPECT_EQ(system.triangles().size(), 2u * 4 * 3);
  // At rest length: the cloth starts without stress.
  const ParticleState state(system.state(), system.masses());
  for (const Spring& s : springs->springs()) {
    EXPECT_NEAR((state.position(s.i) - state.position(s.j)).norm(), s.restLength, 1e-12);
  }
}

TEST(Cloth, PinSetsAndIndices) {
  ClothOptions o;
  o.columns = 4;
  o.rows = 3;
  o.pin = "top-corners";
  EXPECT_EQ(clothPinSet(o), (std::vector<std::size_t>{0, 3}));
  o.pin = "corners";
  EXPECT_EQ(clothPinSet(o), (std::vector<std::size_t>{0, 3, 8, 11}));
  o.pin = "top-edge";
  EXPECT_EQ(clothPinSet(o).size(), 4u);
  o.pin = "left-edge";
  EXPECT_EQ(clothPinSet(o), (std::vector<std::size_t>{0, 4, 8}));
  o.pin = "middle";
  EXPECT_THROW(clothPinSet(o), std::invalid_argument);
  o.pin = "none";
  o.pinnedIndices = {12};
  ParticleSystem system;
  EXPECT_THROW(addCloth(system, o), std::invalid_argument);
}

TEST(Aerodynamics, FaceOnDragAndNoLift) {
  // A right triangle of area 0.5 m^2 in the x-y plane moving along +z at 2 m/s in still air:
  // drag 1/2 rho v^2 A C_d = 0.5 * 1.2 * 4 * 0.5 * 1 = 1.2 N against the motion, no lift.
  ParticleSystem system;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
    system.addParticle({p, Vec3(0, 0, 2), 1.0, false});
  }
  system.addTriangle({0, 1, 2});
  system.addForce(std::make_unique<Aerodynamics>(system.triangles(), WindField{}));
  std::vector<double> dX(system.dimension());
  system.evaluateDerivatives(system.state(), 0.0, dX);
  Vec3 total = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    total += Vec3(dX[6 * i + 3], dX[6 * i + 4], dX[6 * i + 5]);
  EXPECT_NEAR((total - Vec3(0, 0, -1.2)).norm(), 0, 1e-12);
}

TEST(Aerodynamics, WindOnAStillSheetPushesItAlongTheWindAndLiftsAcross) {
  // Wind at 45 degrees to a sheet: u = v - w = -w, cos a = sin a = 1/sqrt 2.
  ParticleSystem system;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)})
    system.addParticle({p});
  system.addTriangle({0, 1, 2});
  WindField wind;
  wind.velocity = Vec3(0, 3, 3);  // |w| = 3 sqrt 2
  Aerodynamics::Coefficients c{1.0, 1.0, 1.0};
  system.addForce(std::make_unique<Aerodynamics>(system.triangles(), wind, c));
  std::vector<double> dX(system.dimension());
  system.evaluateDerivatives(system.state(), 0.0, dX);
  Vec3 total = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    total += Vec3(dX[6 * i + 3], dX[6 * i + 4], dX[6 * i + 5]);
  const double q = 0.5 * 1.0 * 18 * 0.5;  // 1/2 rho |u|^2 A
  const double s = std::sqrt(0.5);
  // drag q cos a along w; lift q cos a sin a along -(n - cos a u_hat), n = -z facing u
  const Vec3 drag = q * s * Vec3(0, s, s);
  const Vec3 lift = -q * s * (Vec3(0, 0, -1) - s * Vec3(0, -s, -s));
  EXPECT_NEAR((total - (drag + lift)).norm(), 0, 1e-12);
}

TEST(Aerodynamics, GustsVaryInTimeAndSpace) {
  WindField wind{Vec3(4, 0, 0), 0.5, 2.0, 8.0};
  EXPECT_NEAR((wind.at(Vec3::Zero(), 0.5) - Vec3(6, 0, 0)).norm(), 0, 1e-12);   // a peak
  EXPECT_NEAR((wind.at(Vec3(4, 0, 0), 0.5) - Vec3(2, 0, 0)).norm(), 0, 1e-12);  // half a wave on
  EXPECT_NEAR((wind.at(Vec3::Zero(), 1.5) - Vec3(2, 0, 0)).norm(), 0, 1e-12);   // a lull
}

}  // namespace
}  // namespace phase
