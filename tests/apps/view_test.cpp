// `phase view` under Xvfb (a virtual X display, Mesa's software rasteriser): it opens a window,
// draws frames, switches the integrator from a script and exits cleanly with a screenshot that
// is not blank; without a display it fails with one line that suggests `phase render`.
#include <gtest/gtest.h>

#include "image_file.hpp"
#include "phase_process.hpp"

namespace {

namespace fs = std::filesystem;
using phase::testing::Outcome;

class View : public phase::testing::ScratchTest {};

TEST_F(View, ScriptedRunUnderXvfbSwitchesTheIntegratorAndTakesAScreenshot) {
  const fs::path shot = dir_ / "shot.png";
  const Outcome o =
      shell(phase::testing::viewerEnvironment() + "xvfb-run -a -s '-screen 0 1024x768x24' " +
            std::string(PHASE_CLI) + " view string --frames 30 --script integrator=euler@10 " +
            "--width 640 --height 400 --screenshot " + shot.string());
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("frame 10: integrator euler"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("30 frames"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("integrator euler"), std::string::npos) << o.out;
  const auto image = phase::render::readPng(shot);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 400);
  // Not blank: a good share of pixels differ from the top-right corner's background colour
  // (the particles, the springs and the control panel).
  const std::size_t corner = (static_cast<std::size_t>(image.width) - 1) * 3;
  std::size_t differing = 0;
  for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
    int d = 0;
    for (std::size_t c = 0; c < 3; ++c)
      d = std::max(d, std::abs(int(image.rgb[p + c]) - int(image.rgb[corner + c])));
    differing += d > 30 ? 1 : 0;
  }
  EXPECT_GT(differing, image.rgb.size() / 3 / 50) << "the screenshot looks blank";
  EXPECT_FALSE(fs::exists(dir_ / "imgui.ini"));
}

/// Where the cloth is in a screenshot: the count and mean column of its pixels, those of the
/// lit blue front or red back of the mesh (the renderer's kClothFront, kClothBack).
struct ClothPixels {
  std::size_t count = 0;
  double meanX = 0;
};

ClothPixels clothPixels(const phase::render::Image& image) {
  ClothPixels c;
  double sumX = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const auto* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      const int r = p[0], g = p[1], b = p[2];
      const bool front = b > r + 60 && b > g + 25;
      const bool back = r > g + 60 && r > b + 60 && g < r / 2 + 40 && b > g - 30;
      if (front || back) ++c.count, sumX += x;
    }
  }
  if (c.count > 0) c.meanX = sumX / static_cast<double>(c.count);
  return c;
}

// The cloth scene: colliders act (the cloth settles on the ball instead of falling through),
// the cloth is drawn as a mesh, and it sits in the middle of the 3-D view right of the panel,
// not half under it.
TEST_F(View, ClothSceneShowsTheMeshRightOfThePanel) {
  const fs::path shot = dir_ / "cloth.png";
  const Outcome o =
      shell(phase::testing::viewerEnvironment() + "xvfb-run -a -s '-screen 0 1024x768x24' " +
            std::string(PHASE_CLI) + " view " + PHASE_SOURCE_DIR +
            "/scenes/cloth-on-sphere.toml --frames 24 --width 960 --height 540 " + "--screenshot " +
            shot.string());
  ASSERT_EQ(o.code, 0) << o.out << o.err;
  const auto image = phase::render::readPng(shot);
  ASSERT_EQ(image.width, 960);
  const ClothPixels cloth = clothPixels(image);
  EXPECT_GT(cloth.count, image.rgb.size() / 3 / 50) << "no cloth mesh in the screenshot";
  // The panel takes the left 340 pixels; the view's centre is at 340 + 620 / 2 = 650.
  EXPECT_GT(cloth.meanX, 560) << "the cloth is not centred in the 3-D view";
  EXPECT_LT(cloth.meanX, 740);
}

// Issue 13: switching to baraff_witkin at a frame-sized step by script, on the two scenes whose
// cursor spring and wind once made the viewer quit; it runs on and still draws a cloth.
TEST_F(View, SwitchingToBaraffWitkinAtAFrameStepKeepsTheClothScenesRunning) {
  for (const char* scene : {"cloth-on-sphere", "flag"}) {
    SCOPED_TRACE(scene);
    const fs::path shot = dir_ / (std::string(scene) + ".png");
    const Outcome o =
        shell(phase::testing::viewerEnvironment() + "xvfb-run -a -s '-screen 0 1024x768x24' " +
              std::string(PHASE_CLI) + " view " + PHASE_SOURCE_DIR + "/scenes/" + scene +
              ".toml --frames 40 --script integrator=baraff_witkin@10,dt=0.0166666666666667@10 " +
              "--width 640 --height 400 --screenshot " + shot.string());
    ASSERT_EQ(o.code, 0) << o.out << o.err;
    EXPECT_NE(o.out.find("frame 10: integrator baraff_witkin"), std::string::npos) << o.out;
    // 10 frames at the scene's dt = 1 ms (167 steps), then 30 frames of one step each.
    EXPECT_NE(o.out.find("40 frames, t = 0.667 s, 197 steps, integrator baraff_witkin"),
              std::string::npos)
        << o.out;
    const ClothPixels cloth = clothPixels(phase::render::readPng(shot));
    EXPECT_GT(cloth.count, 640u * 400u / 50) << "no cloth mesh in the screenshot";
  }
}

// Issue 13: on cloth-fold (stiff springs on 2 g particles, 1/120 s) the explicit methods are
// past their stability limit and run away within a few steps while the strain limit keeps the
// state finite; the viewer says so in the panel and runs on (exit 0, the last good frame kept)
// instead of crawling through self-collision's wild motion; a reset and baraff_witkin go on.
TEST_F(View, ExplicitMethodsRunningAwayOnClothFoldAreReportedAndTheViewerRunsOn) {
  const std::string view = phase::testing::viewerEnvironment() +
                           "xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(PHASE_CLI) +
                           " view " + PHASE_SOURCE_DIR +
                           "/scenes/cloth-fold.toml --width 320 --height 200 ";
  for (const char* method : {"rk4", "verlet"}) {
    SCOPED_TRACE(method);
    const Outcome o = shell(view + "--frames 20 --script integrator=" + method + "@2");
    ASSERT_EQ(o.code, 0) << o.out << o.err;
    EXPECT_NE(o.out.find("phase view: 20 frames, t = "), std::string::npos) << o.out;
    EXPECT_NE(
        o.out.find(std::string("integrator ") + method + "; " + method + ": diverged at t = "),
        std::string::npos)
        << o.out;
    EXPECT_NE(o.out.find("rest lengths relative to each other in one step"), std::string::npos)
        << o.out;
  }
  const Outcome again =
      shell(view + "--frames 40 --script integrator=rk4@2,reset@20,integrator=baraff_witkin@20");
  ASSERT_EQ(again.code, 0) << again.out << again.err;
  // 20 frames of two steps of 1/120 s after the reset, and no divergence left.
  EXPECT_NE(again.out.find("phase view: 40 frames, t = 0.3333 s, 40 steps, integrator "
                           "baraff_witkin\n"),
            std::string::npos)
      << again.out;
}

// An adaptive method on a scene where nothing acts between steps runs error-controlled at the
// tolerances; on a scene with colliders it takes fixed steps of dt, as `phase run` does.
TEST_F(View, AdaptiveMethodsAreErrorControlledUnlessSomethingActsBetweenSteps) {
  const std::string view = phase::testing::viewerEnvironment() + "xvfb-run -a " +
                           std::string(PHASE_CLI) + " view --width 320 --height 200 --frames 20 ";
  const Outcome loose = shell(view + "--script integrator=dopri5@0,rtol=1e-3@0,atol=1e-3@0");
  ASSERT_EQ(loose.code, 0) << loose.out << loose.err;
  EXPECT_NE(loose.out.find("integrator dopri5 (error-controlled)"), std::string::npos) << loose.out;
  const Outcome tight = shell(view + "--script integrator=dopri5@0,rtol=1e-9@0,atol=1e-9@0");
  ASSERT_EQ(tight.code, 0) << tight.out << tight.err;
  const auto steps = [](const std::string& out) {
    const auto at = out.find(" steps,");
    return std::stoul(out.substr(out.rfind(' ', at - 1) + 1));
  };
  EXPECT_GT(steps(tight.out), 2 * steps(loose.out)) << loose.out << tight.out;

  const Outcome fixed =
      shell(view + PHASE_SOURCE_DIR +
            "/scenes/cloth-on-sphere.toml --script integrator=dopri5@0,dt=0.005@0");
  ASSERT_EQ(fixed.code, 0) << fixed.out << fixed.err;
  EXPECT_NE(fixed.out.find("frame 0: integrator dopri5\n"), std::string::npos) << fixed.out;
  EXPECT_NE(fixed.out.find(", 67 steps,"), std::string::npos) << fixed.out;  // 20/60 s in 0.005
}

TEST_F(View, WithoutADisplayOneLineSuggestingRender) {
  const Outcome o = shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(PHASE_CLI) + " view");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("phase render"), std::string::npos) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
}

TEST_F(View, ABadScriptIsAUsageError) {
  const Outcome o = shell(phase::testing::viewerEnvironment() + "xvfb-run -a " +
                          std::string(PHASE_CLI) + " view --frames 2 --script integrator=euler");
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_NE(o.err.find("--script"), std::string::npos) << o.err;
}

}  // namespace
