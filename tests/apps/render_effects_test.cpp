// The renderer's effects, drawn on the offscreen context and read back pixel by pixel: a smoke
// sprite's alpha falls off from its centre and with its age; overlapping sprites are composed
// nearest on top whatever order they come in; a cloth has no particle dots unless asked; the
// contact shadow darkens the ground under a ball, more when the ball is lower.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "camera.hpp"
#include "contact_shadow.hpp"
#include "framebuffer.hpp"
#include "offscreen_context.hpp"
#include "renderer.hpp"
#include "smoke.hpp"

namespace {

using namespace phase::render;

constexpr int kSize = 96;

/// One context, renderer and framebuffer for the suite (creating a context costs time).
class RenderEffects : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_ = std::make_unique<OffscreenContext>();
    renderer_ = std::make_unique<Renderer>();
    framebuffer_ = std::make_unique<Framebuffer>(kSize, kSize, 1, true);  // as for smoke
  }
  static void TearDownTestSuite() {
    framebuffer_.reset();
    renderer_.reset();
    context_.reset();
  }

  /// From +z, 4 m away, looking at the origin.
  static OrbitCamera front() {
    OrbitCamera camera;
    camera.azimuth = 0;
    camera.elevation = 0;
    camera.distance = 4;
    return camera;
  }
  static Image draw(const Scene& scene) {
    framebuffer_->bind();
    renderer_->draw(scene, front(), kSize, kSize);
    return framebuffer_->read();
  }

  static inline std::unique_ptr<OffscreenContext> context_;
  static inline std::unique_ptr<Renderer> renderer_;
  static inline std::unique_ptr<Framebuffer> framebuffer_;
};

const std::uint8_t* pixel(const Image& image, int x, int y) {
  return &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
}

/// How much darker than the background's green channel the pixel is (smoke is a grey).
int darkening(const Image& image, const Image& background, int x, int y) {
  return int(pixel(background, x, y)[1]) - int(pixel(image, x, y)[1]);
}

/// Ten smoke particles of one age at the origin: one alone darkens by a few levels only.
Scene smokeAt(float age) {
  Scene s;
  s.points.assign(10, Vec3f::Zero());
  s.smokeAge.assign(10, age);
  s.smokeRadius = 0.5f;
  return s;
}

TEST_F(RenderEffects, ASmokeSpriteFadesFromItsCentreToItsRim) {
  const Image background = draw(Scene{});
  const Image sprite = draw(smokeAt(0.2f));
  const int c = kSize / 2;
  // The sprite's radius is 0.5 * (1 + 1.5 * 0.2) = 0.65 m; seen from 4 m with a 45 degree
  // view, 1 m spans kSize / (2 * 4 * tan(22.5)) = 29 pixels, so the rim is 19 pixels out.
  const int centre = darkening(sprite, background, c, c);
  const int half = darkening(sprite, background, c + 9, c);
  const int rim = darkening(sprite, background, c + 17, c);
  const int outside = darkening(sprite, background, c + 24, c);
  EXPECT_GT(centre, 50);
  EXPECT_GT(centre, half + 10);
  EXPECT_GT(half, rim + 10);
  EXPECT_LE(rim, 8);
  EXPECT_EQ(outside, 0);
  // Smooth: no step of more than a few levels between neighbouring pixels (the whole fall of
  // some 80 levels is spread over 19 pixels).
  for (int x = c; x < c + 20; ++x) {
    EXPECT_LE(
        std::abs(darkening(sprite, background, x, c) - darkening(sprite, background, x + 1, c)), 10)
        << x;
  }
}

TEST_F(RenderEffects, ASmokeSpriteFadesWithAge) {
  const Image background = draw(Scene{});
  const int c = kSize / 2;
  const int young = darkening(draw(smokeAt(0.2f)), background, c, c);
  const int middle = darkening(draw(smokeAt(0.5f)), background, c, c);
  const int old = darkening(draw(smokeAt(0.9f)), background, c, c);
  const int dead = darkening(draw(smokeAt(1.0f)), background, c, c);
  EXPECT_GT(young, middle + 10);
  EXPECT_GT(middle, old + 20);
  EXPECT_EQ(dead, 0);
  // The model behind it: opacity 0.14 (1 - age) after a fade-in over the first 20% of life.
  EXPECT_NEAR(smokeSprite(Vec3f::Zero(), 0.5f, 1).opacity, 0.14f * 0.5f, 1e-6f);
  EXPECT_NEAR(smokeSprite(Vec3f::Zero(), 0.1f, 1).opacity, 0.5f * 0.14f * 0.9f, 1e-6f);
  EXPECT_EQ(smokeSprite(Vec3f::Zero(), 0, 1).opacity, 0);  // born invisible: no popping
  EXPECT_FLOAT_EQ(smokeSprite(Vec3f::Zero(), 1, 1).radius, 2.5f);
}

/// Two overlapping strong sprites, red nearer the camera (+z) than blue.
Scene twoSprites(bool nearFirst) {
  const Sprite red{Vec3f(0, 0, 0.5f), 0.6f, Vec3f(1, 0, 0), 0.9f};
  const Sprite blue{Vec3f(0.1f, 0, -0.5f), 0.6f, Vec3f(0, 0, 1), 0.9f};
  Scene s;
  s.sprites = nearFirst ? std::vector<Sprite>{red, blue} : std::vector<Sprite>{blue, red};
  return s;
}

TEST_F(RenderEffects, TheNearerSpriteIsOnTopWhateverTheOrder) {
  const int c = kSize / 2;
  for (bool nearFirst : {true, false}) {
    SCOPED_TRACE(nearFirst ? "near one submitted first" : "far one submitted first");
    const Image image = draw(twoSprites(nearFirst));
    const std::uint8_t* p = pixel(image, c, c);
    // Red over blue at 0.9 opacity each: red 0.9 + 0.1 * 0.1 * bg, blue 0.1 * 0.9 + ...
    EXPECT_GT(p[0], 200);
    EXPECT_LT(p[2], 60);
  }
  EXPECT_EQ(draw(twoSprites(true)).rgb, draw(twoSprites(false)).rgb);
}

// Smoke is depth tested: a ball in front of it hides it, and smoke in front of the ball
// tints the ball; the ball's own depth is not hidden by the sprite's square.
TEST_F(RenderEffects, SmokeBehindASolidIsHiddenAndInFrontTintsIt) {
  const int c = kSize / 2;
  Scene behind;
  behind.spheres.push_back({Vec3f(0, 0, 0.5f), 0.3f});
  const Image ball = draw(behind);
  behind.sprites.push_back({Vec3f(0, 0, -0.5f), 0.6f, Vec3f(1, 0, 0), 0.9f});
  const Image hidden = draw(behind);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(pixel(hidden, c, c)[k], pixel(ball, c, c)[k]) << k;
  Scene inFront;
  inFront.spheres.push_back({Vec3f(0, 0, 0.5f), 0.3f});
  inFront.sprites.push_back({Vec3f(0, 0, 1.5f), 0.6f, Vec3f(1, 0, 0), 0.9f});
  const Image tinted = draw(inFront);  // kept alive: pixel() points into it
  const std::uint8_t* p = pixel(tinted, c, c);
  EXPECT_GT(p[0], 200);
  EXPECT_LT(p[1], 60);
}

TEST(SortBackToFront, OrdersByDepthAlongTheView) {
  OrbitCamera camera;
  camera.azimuth = 90;  // looking along -x from +x
  camera.elevation = 0;
  std::vector<Sprite> sprites(3);
  sprites[0].center = Vec3f(1, 0, 0);
  sprites[1].center = Vec3f(-2, 5, 0);  // the farthest: depth is along x, not y
  sprites[2].center = Vec3f(0, 0, 3);
  sortBackToFront(sprites, camera.view());
  EXPECT_EQ(sprites[0].center.x(), -2);
  EXPECT_EQ(sprites[1].center.x(), 0);
  EXPECT_EQ(sprites[2].center.x(), 1);
}

/// A 3 x 3 cloth facing the camera with its particles on it.
Scene cloth(bool showParticles) {
  Scene s;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i)
      s.points.emplace_back(0.6f * static_cast<float>(i - 1), 0.6f * static_cast<float>(j - 1), 0);
  }
  for (std::uint32_t j = 0; j < 2; ++j) {
    for (std::uint32_t i = 0; i < 2; ++i) {
      const std::uint32_t a = 3 * j + i;
      s.triangles.push_back({a, a + 1, a + 4});
      s.triangles.push_back({a, a + 4, a + 3});
    }
  }
  s.pointRadius = 0.08f;
  s.showMeshParticles = showParticles;
  return s;
}

/// Pixels of the particles' orange (the renderer's kParticleColor, lit): red well above
/// green, green well above blue.
std::size_t orangePixels(const Image& image) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
    const int r = image.rgb[p], g = image.rgb[p + 1], b = image.rgb[p + 2];
    n += r > g + 50 && g > b + 30 ? 1 : 0;
  }
  return n;
}

TEST_F(RenderEffects, AClothHasParticleDotsOnlyWhenAsked) {
  EXPECT_EQ(orangePixels(draw(cloth(false))), 0u);
  // Nine dots of radius 0.08 m, about 2.3 pixels each: some 100 pixels.
  EXPECT_GT(orangePixels(draw(cloth(true))), 60u);
  Scene pinned = cloth(false);
  pinned.pinned.assign(9, 0);
  pinned.pinned[6] = 1;  // a pin keeps its marker, in the pinned colour, not orange
  const Image withPin = draw(pinned);
  EXPECT_EQ(orangePixels(withPin), 0u);
  const Eigen::Vector3f at = front().toScreen(pinned.points[6], kSize, kSize);
  EXPECT_LT(pixel(withPin, int(at.x()), int(at.y()))[2], 120);  // dark, not the blue cloth
  EXPECT_GT(pixel(draw(cloth(false)), int(at.x()), int(at.y()))[2], 150);
}

/// A ground plane at y = 0 and one ball of radius 0.3 m with its bottom `gap` m above it.
Scene ballOverGround(float gap) {
  Scene s;
  s.planes.push_back({Vec3f::Zero(), Vec3f::UnitY(), 4});
  s.spheres.push_back({Vec3f(0, 0.3f + gap, 0), 0.3f});
  return s;
}

TEST(ContactShadow, IsDarkUnderABallAtRestAndFadesAsItRises) {
  const PlaneCollider ground{Vec3f::Zero(), Vec3f::UnitY(), 4};
  const Eigen::Vector2f below = PlaneFrame(ground).local(Vec3f::Zero());
  const auto resting = shadowBlobs(ballOverGround(0), ground);
  const auto hovering = shadowBlobs(ballOverGround(1), ground);
  ASSERT_EQ(resting.size(), 1u);
  ASSERT_EQ(hovering.size(), 1u);
  EXPECT_EQ(occlusionAt(resting, below), 1.0f);  // saturated under the contact
  EXPECT_GT(occlusionAt(hovering, below), 0.05f);
  EXPECT_LT(occlusionAt(hovering, below), 0.5f);
  EXPECT_GT(hovering[0].radius, resting[0].radius);  // softer, wider
  // Beside the ball, 0.5 m out: the resting ball's shadow has ended, the high one's not.
  const Eigen::Vector2f beside = PlaneFrame(ground).local(Vec3f(0.5f, 0, 0));
  EXPECT_EQ(occlusionAt(resting, beside), 0.0f);
  EXPECT_GT(occlusionAt(hovering, beside), 0.0f);
  // Below the ground, nothing is cast.
  Scene under;
  under.spheres.push_back({Vec3f(0, -1, 0), 0.3f});
  EXPECT_TRUE(shadowBlobs(under, ground).empty());
}

TEST(ContactShadow, AClothCastsAnEvenShadowThatLightensWithHeight) {
  const PlaneCollider ground{Vec3f::Zero(), Vec3f::UnitY(), 4};
  for (float height : {0.2f, 1.0f}) {
    SCOPED_TRACE(height);
    // A 21 x 21 sheet of 1.6 m, flat at `height`.
    Scene s;
    for (int j = 0; j <= 20; ++j) {
      for (int i = 0; i <= 20; ++i)
        s.points.emplace_back(0.08f * static_cast<float>(i - 10), height,
                              0.08f * static_cast<float>(j - 10));
    }
    for (std::uint32_t j = 0; j < 20; ++j) {
      for (std::uint32_t i = 0; i < 20; ++i) {
        const std::uint32_t a = 21 * j + i;
        s.triangles.push_back({a, a + 1, a + 22});
        s.triangles.push_back({a, a + 22, a + 21});
      }
    }
    s.pointRadius = 0.01f;
    const auto blobs = shadowBlobs(s, ground);
    const PlaneFrame frame(ground);
    const float centre = occlusionAt(blobs, frame.local(Vec3f::Zero()));
    const float offCentre = occlusionAt(blobs, frame.local(Vec3f(0.3f, 0, 0.2f)));
    // The blobs of the vertices sum to the attenuation 1 / (1 + h), evenly.
    EXPECT_NEAR(centre, std::min(1.0f, 1.0f / (1 + height)), 0.15f);
    EXPECT_NEAR(offCentre, centre, 0.05f);
    EXPECT_LT(occlusionAt(blobs, frame.local(Vec3f(1.8f, 0, 0))), 0.02f);  // far outside
  }
}

TEST_F(RenderEffects, TheGroundIsDarkerUnderALowBallThanAHighOne) {
  // Seen from 4 m at 60 degrees the ball hides the point below it.
  OrbitCamera camera;
  camera.elevation = 60;
  camera.distance = 4;
  auto groundAt = [&](const Scene& s, const Vec3f& p) {
    framebuffer_->bind();
    renderer_->draw(s, camera, kSize, kSize);
    const Image image = framebuffer_->read();
    const Eigen::Vector3f at = camera.toScreen(p, kSize, kSize);
    return int(pixel(image, int(at.x()), int(at.y()))[1]);
  };
  Scene bare;
  bare.planes.push_back({Vec3f::Zero(), Vec3f::UnitY(), 4});
  // In front of the ball's contact point, visible past the ball from this camera.
  const Vec3f front(0, 0, 0.25f);
  const int lit = groundAt(bare, front);
  const int low = groundAt(ballOverGround(0), front);
  const int high = groundAt(ballOverGround(0.8f), front);
  EXPECT_LT(low, lit - 30);
  EXPECT_LT(high, lit - 5);
  EXPECT_GT(high, low + 10);
}

}  // namespace
