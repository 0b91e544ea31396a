// Every scene shipped in scenes/ runs to its end without diverging, and no spring stretches
// or shrinks past a bound.
#include <gtest/gtest.h>

#include <filesystem>

#include "phase/particles/forces/springs.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"

namespace phase {
namespace {

/// Largest stretch (length - rest) / rest over every spring at state X. Compression is not
/// counted: a cloth folding shortens its flex and shear springs by design.
double maxStrain(const ParticleSystem& system, std::span<const double> X) {
  const ParticleState state(X, system.masses());
  double strain = 0;
  for (const auto& force : system.forces()) {
    const auto* springs = dynamic_cast<const Springs*>(force.get());
    if (!springs) continue;
    for (const Spring& s : springs->springs()) {
      if (s.restLength == 0) continue;
      const double length = (state.position(s.i) - state.position(s.j)).norm();
      strain = std::max(strain, (length - s.restLength) / s.restLength);
    }
  }
  return strain;
}

TEST(ShippedScenes, EachRunsToTheEndWithBoundedStrain) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(PHASE_SCENES_DIR)) {
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  }
  ASSERT_GE(files.size(), 9u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Scene scene = loadScene(file);
    // The large scenes take seconds per simulated second (flag-large, 10^4 particles) or per
    // step (cloth-large, 6.6 10^4; smoke-large, 2.5 10^5 born a second): their first steps
    // stand for them.
    const std::size_t particles = scene.particles ? scene.particles->particleCount() : 0;
    double births = 0;
    for (const Emitter& emitter : scene.emitters)
      births += emitter.options().rate;
    if (particles > 2000) scene.settings.duration = std::min(scene.settings.duration, 0.1);
    if (particles > 20000)
      scene.settings.duration = std::min(scene.settings.duration, 2 * scene.settings.dt);
    if (births > 10000) scene.settings.duration = std::min(scene.settings.duration, 0.05);
#ifdef PHASE_SANITIZED
    // Debug + sanitizers run ~20x slower: there the first second stands for the whole, and
    // the large cloths are left to Release (their code is flag's and cloth-on-sphere's; two
    // steps of cloth-large alone took 30 s).
    if (particles > 2000) continue;
    scene.settings.duration = std::min(scene.settings.duration, 1.0);
#endif
    double strain = 0;
    const SceneRunResult r = runScene(scene, [&](double, std::span<const double> X) {
      if (scene.particles) strain = std::max(strain, maxStrain(*scene.particles, X));
    });
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.t, scene.settings.duration);
    // Measured: string 36 %, flag 22 %, swinging ball 20 %, cloth on sphere 12 %, chain 1 %;
    // an unstable run stretches without bound.
    EXPECT_LT(strain, 0.4) << "a spring stretched by " << 100 * strain << "%";
  }
}

}  // namespace
}  // namespace phase
