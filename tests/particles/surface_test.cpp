// Surfaces: a cloth names its triangles and gives each of its particles its grid uv; emitted
// particles keep their birth time; both follow particles that are removed.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "phase/particles/emitter.hpp"
#include "phase/particles/systems/cloth.hpp"

namespace phase {
namespace {

TEST(Surface, AClothIsOneSurfaceWithItsTrianglesAndGridUv) {
  ParticleSystem system;
  system.addParticle({.position = {5, 5, 5}});  // a particle before the cloth
  ClothOptions o;
  o.columns = 3;
  o.rows = 2;
  addCloth(system, o);
  ASSERT_EQ(system.surfaces().size(), 1u);
  const Surface& s = system.surfaces()[0];
  EXPECT_EQ(s.name, "cloth");
  EXPECT_EQ(s.firstTriangle, 0u);
  EXPECT_EQ(s.triangleCount, 4u);  // 2 cells, 2 triangles each
  ASSERT_EQ(s.particles.size(), 6u);
  EXPECT_EQ(s.particles[0], 1u);
  EXPECT_EQ(s.particles[5], 6u);
  // (column / 2, row / 1) for the particle at (row, column).
  const std::array<double, 2> expected[] = {{0, 0}, {0.5, 0}, {1, 0}, {0, 1}, {0.5, 1}, {1, 1}};
  for (std::size_t k = 0; k < 6; ++k)
    EXPECT_EQ(s.uv[k], expected[k]) << k;
}

TEST(Surface, LaterClothsAreNumberedOrNamed) {
  ParticleSystem system;
  ClothOptions o;
  o.columns = o.rows = 2;
  addCloth(system, o);
  addCloth(system, o);
  o.name = "flag";
  addCloth(system, o);
  ASSERT_EQ(system.surfaces().size(), 3u);
  EXPECT_EQ(system.surfaces()[1].name, "cloth_2");
  EXPECT_EQ(system.surfaces()[1].firstTriangle, 2u);
  EXPECT_EQ(system.surfaces()[2].name, "flag");
  EXPECT_EQ(system.surfaces()[2].firstTriangle, 4u);
  EXPECT_EQ(system.surfaces()[2].particles[0], 8u);
}

TEST(Surface, BadNamesAreRefusedBeforeAnythingIsAdded) {
  ParticleSystem system;
  ClothOptions o;
  o.columns = o.rows = 2;
  o.name = "my cloth";
  EXPECT_THROW(addCloth(system, o), std::invalid_argument);
  EXPECT_EQ(system.particleCount(), 0u);
  o.name = "sheet";
  addCloth(system, o);
  try {
    addCloth(system, o);
    FAIL() << "a second 'sheet' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sheet' is taken"), std::string::npos) << e.what();
  }
  EXPECT_EQ(system.particleCount(), 4u);
}

TEST(Surface, AddSurfaceChecksItsRanges) {
  ParticleSystem system;
  for (int i = 0; i < 3; ++i)
    system.addParticle({.position = {double(i), 0, 0}});
  system.addTriangle({0, 1, 2});
  EXPECT_THROW(system.addSurface({"s", 0, 2, {0, 1, 2}, {{0, 0}, {1, 0}, {0, 1}}}),
               std::invalid_argument);  // 2 triangles, 1 exists
  EXPECT_THROW(system.addSurface({"s", 0, 1, {0, 1, 3}, {{0, 0}, {1, 0}, {0, 1}}}),
               std::invalid_argument);  // particle 3
  EXPECT_THROW(system.addSurface({"s", 0, 1, {0, 1, 1}, {{0, 0}, {1, 0}, {0, 1}}}),
               std::invalid_argument);  // particle 1 twice
  EXPECT_THROW(system.addSurface({"s", 0, 1, {0, 1, 2}, {{0, 0}, {1, 0}}}),
               std::invalid_argument);  // a uv short
  EXPECT_THROW(system.addSurface({"s", 0, 1, {0, 1, 2}, {{0, 0}, {1, 0}, {0, 1.5}}}),
               std::invalid_argument);  // outside [0, 1]
  EXPECT_EQ(system.addSurface({"s", 0, 1, {0, 1, 2}, {{0, 0}, {1, 0}, {0, 1}}}), 0u);
}

TEST(Surface, RemovingParticlesRenumbersSurfacesAndTheirRanges) {
  ParticleSystem system;
  ClothOptions o;
  o.columns = 3;
  o.rows = 2;
  addCloth(system, o);  // particles 0..5, triangles 0..3
  addCloth(system, o);  // particles 6..11, triangles 4..7
  // Particle 0 is a corner of triangles 0 and 1 (the first cell's) only.
  system.removeParticles({0});
  const Surface& a = system.surfaces()[0];
  const Surface& b = system.surfaces()[1];
  EXPECT_EQ(a.firstTriangle, 0u);
  EXPECT_EQ(a.triangleCount, 2u);
  ASSERT_EQ(a.particles.size(), 5u);
  EXPECT_EQ(a.particles[0], 0u);  // was particle 1, at (row 0, column 1)
  EXPECT_EQ(a.uv[0], (std::array<double, 2>{0.5, 0}));
  EXPECT_EQ(b.firstTriangle, 2u);
  EXPECT_EQ(b.triangleCount, 4u);
  EXPECT_EQ(b.particles[0], 5u);
  EXPECT_EQ(system.triangles()[b.firstTriangle][0], 5u);
}

TEST(Surface, EmittedParticlesKeepTheirBirthTime) {
  ParticleSystem system;
  system.addParticle({});
  EXPECT_TRUE(std::isnan(system.bornAt(0)));
  EmitterOptions o;
  o.rate = 4;
  o.lifetime = 1;
  Emitter emitter(o);
  ASSERT_EQ(emitter.emit(system, 0, 1), 4u);
  // Four births spread evenly over (0, 1], each expiring a lifetime later.
  for (std::size_t k = 1; k <= 4; ++k) {
    EXPECT_DOUBLE_EQ(system.bornAt(k), 0.25 * static_cast<double>(k)) << k;
    EXPECT_DOUBLE_EQ(system.particle(k).expiresAt, system.bornAt(k) + 1) << k;
  }
  EXPECT_EQ(system.removeExpired(1.5), 2u);  // born at 0.25 and 0.5
  ASSERT_EQ(system.particleCount(), 3u);
  EXPECT_TRUE(std::isnan(system.bornAt(0)));
  EXPECT_DOUBLE_EQ(system.bornAt(1), 0.75);
  EXPECT_DOUBLE_EQ(system.particle(2).bornAt, 1.0);
  EXPECT_THROW(system.addParticle({.bornAt = INFINITY}), std::invalid_argument);
}

}  // namespace
}  // namespace phase
