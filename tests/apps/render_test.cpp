// `phase render`: offscreen frames that match a reference image, change over time, and encode
// into a valid MP4 and GIF; bad input writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "image_file.hpp"
#include "phase_process.hpp"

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

TEST_F(Render, BadInputIsOneLineAndWritesNothing) {
  for (const std::string args :
       {"render string --out OUT.avi", "render string --width 641 --out OUT.mp4",
        "render string --width 8 --out OUT", "render nosuch --out OUT.mp4",
        "render string --elevation 90 --out OUT", "render string --set mass=-1 --out OUT.gif",
        "render string"}) {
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
