// `phase render`: offscreen frames that match a reference image, change over time, and encode
// into a valid MP4 and GIF; one frame into a PNG; every shipped scene and built-in system
// matches its reference image; --show-particles puts dots on a cloth; a scene's [camera] puts
// its target at the centre; the camera frames the scene as it starts; bad input writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "framing.hpp"
#include "image_file.hpp"
#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase_process.hpp"
#include "system_scene.hpp"

namespace {

namespace fs = std::filesystem;
using phase::render::Image;
using phase::testing::Outcome;

/// Fraction of pixels whose largest channel difference exceeds `threshold`.
double differingFraction(const Image& a, const Image& b, int threshold) {
  std::size_t differing = 0;
  for (std::size_t p = 0; p < a.rgb.size(); p += 3) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c)
      worst = std::max(worst, std::abs(int(a.rgb[p + c]) - int(b.rgb[p + c])));
    differing += worst > threshold ? 1 : 0;
  }
  return static_cast<double>(differing) / static_cast<double>(a.rgb.size() / 3);
}

// The fixed scene: a five-mass string half a second into its swing, 160 x 120, camera given.
const char* kFixedRender =
    "render string --set particles=5 --duration 0.5 --fps 4 --width 160 --height 120 "
    "--azimuth 20 --elevation 15 --distance 4.5";

class Render : public phase::testing::ScratchTest {};

TEST_F(Render, MatchesTheReferenceImageAndMoves) {
  const fs::path frames = dir_ / "frames";
  const Outcome o = phase(std::string(kFixedRender) + " --out " + frames.string());
  ASSERT_EQ(o.code, 0) << o.err;
  ASSERT_TRUE(fs::exists(frames / "frame_00002.png"));
  EXPECT_FALSE(fs::exists(frames / "frame_00003.png"));  // t = 0, 0.25, 0.5

  const Image first = phase::render::readPng(frames / "frame_00000.png");
  const Image last = phase::render::readPng(frames / "frame_00002.png");
  const Image reference = phase::render::readPng(PHASE_TEST_DATA "/string_render_reference.png");
  ASSERT_EQ(last.width, reference.width);
  ASSERT_EQ(last.height, reference.height);
  // Software rasterisers of other versions may round a few edge pixels differently.
  EXPECT_LT(differingFraction(last, reference, 40), 0.005);
  // The string has swung: its particles moved across many pixels.
  EXPECT_GT(differingFraction(first, last, 40), 0.01);
  for (const auto& entry : fs::directory_iterator(dir_))  // the staging folder is gone
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
}

TEST_F(Render, WritesAnMp4ThatFfprobeReads) {
  const fs::path video = dir_ / "string.mp4";
  const Outcome o =
      phase("render string --duration 1 --fps 20 --width 320 --height 240 --out " + video.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const Outcome probe = shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
      video.string());
  ASSERT_EQ(probe.code, 0) << probe.err;
  EXPECT_EQ(probe.out, "h264,320,240,21\n");  // t = 0, 0.05, ..., 1
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 3)
      << "only the video and the captured output";
}

TEST_F(Render, WritesAGif) {
  const fs::path gif = dir_ / "string.gif";
  const Outcome o =
      phase("render string --duration 0.5 --fps 10 --width 64 --height 48 --out " + gif.string());
  ASSERT_EQ(o.code, 0) << o.err;
  const Outcome probe = shell(
      "ffprobe -v error -count_frames -show_entries stream=codec_name,nb_read_frames "
      "-of csv=p=0 " +
      gif.string());
  EXPECT_EQ(probe.out, "gif,6\n") << probe.err;
}

// A scene file with a sphere collider: the ball is drawn. The same scene without its sphere
// (a copy with that collider cut out) renders the first frame alike but for the ball.
TEST_F(Render, ASceneFileDrawsItsSphereCollider) {
  const std::string scene = phase::testing::slurp(PHASE_SOURCE_DIR "/scenes/cloth-on-sphere.toml");
  const auto sphere = scene.find("[[collider]]\ntype = \"sphere\"");
  ASSERT_NE(sphere, std::string::npos);
  const auto next = scene.find("[[collider]]", sphere + 1);
  {
    std::ofstream out(dir_ / "no-sphere.toml");
    out << scene.substr(0, sphere) << scene.substr(next);
  }
  const std::string args =
      " --duration 0.05 --fps 20 --width 160 --height 120 --azimuth 20 --elevation 15 --out ";
  const Outcome with = phase("render " PHASE_SOURCE_DIR "/scenes/cloth-on-sphere.toml" + args +
                             (dir_ / "with").string());
  ASSERT_EQ(with.code, 0) << with.err;
  const Outcome without =
      phase("render " + (dir_ / "no-sphere.toml").string() + args + (dir_ / "without").string());
  ASSERT_EQ(without.code, 0) << without.err;
  const Image a = phase::render::readPng(dir_ / "with" / "frame_00000.png");
  const Image b = phase::render::readPng(dir_ / "without" / "frame_00000.png");
  ASSERT_EQ(a.width, b.width);
  // The ball (radius 0.5 m under a 1.6 m cloth) covers several percent of the image.
  EXPECT_GT(differingFraction(a, b, 20), 0.03);
}

/// The mean absolute difference per channel, in levels.
double meanDifference(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

// One frame of each shipped scene and built-in system at a fixed time, 320 x 240, against
// tests/apps/data/NAME_render_reference.png. PHASE_UPDATE_REFERENCES=1 rewrites the references
// instead (look at every one before committing it).
struct Reference {
  const char* name;
  const char* source;  // a scene file under scenes/, or a built-in system
  const char* time;    // s: the frame's time (--duration)
};

const Reference kReferences[] = {
    {"cloth-on-sphere", "scenes/cloth-on-sphere.toml", "1.5"},
    {"cloth-fold", "scenes/cloth-fold.toml", "1.2"},
    {"flag", "scenes/flag.toml", "1"},
    {"pendulum-chain", "scenes/pendulum-chain.toml", "1"},
    {"smoke", "scenes/smoke.toml", "2.5"},
    {"string-scene", "scenes/string.toml", "1"},
    {"swinging-ball", "scenes/swinging-ball.toml", "0.9"},
    {"circle", "circle", "1"},
    {"pendulum", "pendulum", "1"},
};

TEST_F(Render, EveryShippedSceneMatchesItsReferenceImage) {
  const bool update = std::getenv("PHASE_UPDATE_REFERENCES") != nullptr;
  for (const Reference& r : kReferences) {
    SCOPED_TRACE(r.name);
    const std::string source = std::string(r.source).ends_with(".toml")
                                   ? std::string(PHASE_SOURCE_DIR "/") + r.source
                                   : std::string(r.source);
    const fs::path image = dir_ / (std::string(r.name) + ".png");
    const Outcome o = phase("render " + source + " --duration " + r.time +
                            " --width 320 --height 240 --out " + image.string());
    ASSERT_EQ(o.code, 0) << o.err;
    const fs::path reference =
        fs::path(PHASE_TEST_DATA) / (std::string(r.name) + "_render_reference.png");
    if (update) {
      fs::copy_file(image, reference, fs::copy_options::overwrite_existing);
      continue;
    }
    const Image got = phase::render::readPng(image);
    const Image want = phase::render::readPng(reference);
    ASSERT_EQ(got.width, 320);
    ASSERT_EQ(got.height, 240);
    ASSERT_EQ(want.width, got.width);
    ASSERT_EQ(want.height, got.height);
    // Another software rasteriser may round edges differently; a changed picture moves far
    // more than this (a particle's dot alone is some 0.1% of the pixels).
    EXPECT_LT(meanDifference(got, want), 1.0);
    EXPECT_LT(differingFraction(got, want, 40), 0.003);
  }
  if (update) GTEST_SKIP() << "references rewritten in " PHASE_TEST_DATA;
}

/// Pixels of the particles' lit orange: red well above green, green well above blue.
std::size_t orangePixels(const Image& image) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
    const int r = image.rgb[p], g = image.rgb[p + 1], b = image.rgb[p + 2];
    n += r > g + 50 && g > b + 30 ? 1 : 0;
  }
  return n;
}

TEST_F(Render, AClothHasParticleDotsOnlyWithShowParticles) {
  const std::string args = "render " PHASE_SOURCE_DIR
                           "/scenes/cloth-on-sphere.toml --duration 0 --width 320 --height 240";
  const Outcome plain = phase(args + " --out " + (dir_ / "plain.png").string());
  ASSERT_EQ(plain.code, 0) << plain.err;
  const Outcome dots = phase(args + " --show-particles --out " + (dir_ / "dots.png").string());
  ASSERT_EQ(dots.code, 0) << dots.err;
  EXPECT_EQ(orangePixels(phase::render::readPng(dir_ / "plain.png")), 0u);
  // 400 particles, each a dot of a few pixels.
  EXPECT_GT(orangePixels(phase::render::readPng(dir_ / "dots.png")), 400u);
}

TEST_F(Render, OnePngIsTheFrameAtTheEnd) {
  const Outcome o = phase(std::string(kFixedRender) + " --out " + (dir_ / "last.png").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const Outcome frames = phase(std::string(kFixedRender) + " --out " + (dir_ / "all").string());
  ASSERT_EQ(frames.code, 0) << frames.err;
  const Image single = phase::render::readPng(dir_ / "last.png");
  EXPECT_EQ(single.rgb, phase::render::readPng(dir_ / "all" / "frame_00002.png").rgb);
  EXPECT_NE(o.out.find("1 frames"), std::string::npos) << o.out;
}

// A small ball at the [camera] target; the only particle is behind the camera.
TEST_F(Render, TheSceneCameraPutsItsTargetAtTheCentre) {
  {
    std::ofstream out(dir_ / "camera.toml");
    out << "[simulation]\nduration = 0\n[gravity]\nenabled = false\n"
           "[[points]]\npositions = [[40, 40, 40]]\n"
           "[[collider]]\ntype = \"sphere\"\ncenter = [1, 0.5, -1]\nradius = 0.1\n"
           "[camera]\nposition = [3, 2, 4]\ntarget = [1, 0.5, -1]\nfov = 30\n";
  }
  const Outcome o = phase("render " + (dir_ / "camera.toml").string() +
                          " --width 160 --height 120 --out " + (dir_ / "c.png").string());
  ASSERT_EQ(o.code, 0) << o.err;
  const Image image = phase::render::readPng(dir_ / "c.png");
  double sumX = 0, sumY = 0;
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (std::abs(int(p[0]) - int(image.rgb[0])) + std::abs(int(p[2]) - int(image.rgb[2])) > 40)
        sumX += x, sumY += y, ++n;
    }
  }
  // The ball: 0.1 m seen from 5.6 m with a 30 degree view is some 8 pixels across.
  ASSERT_GT(n, 20u);
  ASSERT_LT(n, 200u);
  EXPECT_NEAR(sumX / static_cast<double>(n), 79.5, 1.0);
  EXPECT_NEAR(sumY / static_cast<double>(n), 59.5, 1.0);
}

/// The box startBounds frames for a built scene, from its state at the start.
void boundsAtStart(const phase::Scene& scene, phase::render::Vec3f& lo, phase::render::Vec3f& hi) {
  std::vector<double> X(scene.system->dimension());
  scene.system->getState(X);
  phase::render::Scene first = phase::render::sceneOf(*scene.system, X);
  phase::render::addColliders(scene, 0, first);
  phase::render::startBounds(scene, first, lo, hi);
}

TEST(StartFraming, FramesTheObjectsAsTheSceneStarts) {
  phase::render::Vec3f lo, hi;
  // The cloth at 1.2 m over a ball of 0.5 m on the ground: not where it will drape.
  boundsAtStart(phase::loadScene(PHASE_SOURCE_DIR "/scenes/cloth-on-sphere.toml"), lo, hi);
  EXPECT_NEAR(lo.y(), 0, 1e-6);
  EXPECT_NEAR(hi.y(), 1.2, 0.05);
  EXPECT_NEAR(lo.x(), -0.8, 0.05);
  EXPECT_NEAR(hi.z(), 0.8, 0.05);
  // Smoke starts empty: the emitter's ball and where its particles head, 0.5 m/s for 3 s.
  boundsAtStart(phase::loadScene(PHASE_SOURCE_DIR "/scenes/smoke.toml"), lo, hi);
  EXPECT_NEAR(lo.y(), -0.05, 1e-6);
  EXPECT_NEAR(hi.y(), 1.5, 1e-6);
  EXPECT_NEAR(hi.x(), 0.05, 1e-6);
  // The circle turns about the origin through its start, (1, 0, 0).
  boundsAtStart(phase::builtinScene("circle"), lo, hi);
  EXPECT_NEAR(lo.x(), -1, 0.05);
  EXPECT_NEAR(hi.y(), 1, 0.05);
}

TEST(StartFraming, ASceneCameraIsTakenAsItIs) {
  const phase::Scene scene = phase::parseScene(
      "[[string]]\n[camera]\nposition = [0, 3, 4]\ntarget = [0, 1, 0]\n"
      "fov = 60\n",
      "camera.toml");
  std::vector<double> X(scene.system->dimension());
  scene.system->getState(X);
  const auto camera =
      phase::render::startCamera(scene, phase::render::sceneOf(*scene.system, X), 20, 15);
  EXPECT_TRUE(camera.eye().isApprox(phase::render::Vec3f(0, 3, 4), 1e-5f));
  EXPECT_TRUE(camera.target.isApprox(phase::render::Vec3f(0, 1, 0)));
  EXPECT_EQ(camera.fovY, 60);
  EXPECT_NEAR(camera.distance, std::sqrt(20.0f), 1e-5f);
}

TEST_F(Render, BadInputIsOneLineAndWritesNothing) {
  for (const std::string args :
       {"render string --out OUT.avi", "render string --width 641 --out OUT.mp4",
        "render string --width 8 --out OUT", "render nosuch --out OUT.mp4",
        "render string --elevation 90 --out OUT", "render string --set mass=-1 --out OUT.gif",
        "render string",
        "render " PHASE_SOURCE_DIR "/tests/scene/errors/camera-fov.toml --out OUT.png",
        "render string --out OUT.png --width 8"}) {
    std::string line = args;
    if (const auto at = line.find("OUT"); at != std::string::npos)
      line.replace(at, 3, (dir_ / "result").string());
    const Outcome o = phase(line);
    EXPECT_EQ(o.code, 2) << line << "\n" << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 2)
      << "only the captured output";
}

TEST_F(Render, ADivergingRunFailsAndWritesNothing) {
  const Outcome o = phase("render string --integrator euler --dt 0.05 --duration 30 --out " +
                          (dir_ / "blowup.mp4").string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_NE(o.err.find("diverged"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "blowup.mp4"));
}

}  // namespace
