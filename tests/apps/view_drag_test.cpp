// `phase view` used as a person uses it: under Xvfb, xdotool presses the left button on the
// pendulum's bob, drags it sideways, lets go and presses Escape; the states the window showed
// (--record-states) have the bob follow the cursor, while the same motion of the mouse without
// the button leaves it hanging where it was.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "phase/scene/builtin_scenes.hpp"
#include "phase_process.hpp"
#include "view_layout.hpp"

namespace {

namespace fs = std::filesystem;
using phase::render::Vec3f;

constexpr int kWidth = 960, kHeight = 540;

/// The bob's positions in the recorded frames (columns X0, X1, X2 of each row).
std::vector<Vec3f> bobPath(const fs::path& csv) {
  std::vector<Vec3f> path;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string field;
    double v[4];
    for (double& x : v) {
      std::getline(row, field, ',');
      x = std::stod(field);
    }
    path.push_back(Vec3f(float(v[1]), float(v[2]), float(v[3])));
  }
  return path;
}

class ViewDrag : public phase::testing::ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    // Xvfb on a display number of its own choosing, which it writes to fd 3 once it is ready.
    background(
        "Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>" + (dir_ / "display").string(),
        "xvfb");
    for (int i = 0; i < 100 && display_.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::stringstream(phase::testing::slurp(dir_ / "display")) >> display_;
    }
    ASSERT_FALSE(display_.empty()) << "Xvfb did not start";
  }
  void TearDown() override {
    const int xvfb = std::atoi(phase::testing::slurp(dir_ / "xvfb.pid").c_str());
    if (xvfb > 0) ::kill(xvfb, SIGTERM);
    ScratchTest::TearDown();
  }

  /// Runs the viewer on the pendulum hanging at rest, moves the mouse from `from` to `to` in
  /// window coordinates (with the left button held when `press`), and returns the bob's path.
  std::vector<Vec3f> drive(const Eigen::Vector2f& from, const Eigen::Vector2f& to, bool press) {
    const fs::path states = dir_ / (press ? "dragged.csv" : "still.csv");
    const std::string env = "DISPLAY=:" + display_ + " " + phase::testing::viewerEnvironment();
    background(env + "timeout 60 " + PHASE_CLI + " view pendulum --set angle=0 --width " +
                   std::to_string(kWidth) + " --height " + std::to_string(kHeight) +
                   " --record-states " + states.string(),
               "view");
    // The window mapped and the viewer a second into its loop before the mouse moves: on a
    // loaded machine a drag sent while the window was still coming up left the bob in place.
    std::string mouse =
        "W=$(timeout 20 xdotool search --sync --onlyvisible --name 'phase view') || exit 3\n"
        "sleep 1\n";
    const auto at = [&](float x, float y) {
      return "xdotool mousemove --window $W " + std::to_string(std::lround(x)) + " " +
             std::to_string(std::lround(y)) + "\n";
    };
    mouse += at(from.x(), from.y()) + "sleep 0.5\n";
    if (press) mouse += "xdotool mousedown 1\nsleep 0.2\n";
    for (int k = 1; k <= 10; ++k) {  // a person's drag: many small moves
      const Eigen::Vector2f p = from + (to - from) * (static_cast<float>(k) / 10);
      mouse += at(p.x(), p.y()) + "sleep 0.05\n";
    }
    // Held there: the bob settles near the cursor. The viewer steps in real time but at most
    // 0.1 s a frame, so on a loaded machine (ctest -j2 beside the sanitizer build) it needs
    // longer than the 1.5 s that suffice when it runs alone.
    mouse += "sleep 3\n";
    if (press) mouse += "xdotool mouseup 1\n";
    mouse += "sleep 0.3\nxdotool key Escape\n";
    std::ofstream(dir_ / "mouse.sh") << mouse;
    const auto o = shell("DISPLAY=:" + display_ + " bash " + (dir_ / "mouse.sh").string());
    EXPECT_EQ(o.code, 0) << o.out << o.err << phase::testing::slurp(dir_ / "view.out");
    const int viewer = std::atoi(phase::testing::slurp(dir_ / "view.pid").c_str());
    for (int i = 0; i < 200 && viewer > 0 && ::kill(viewer, 0) == 0 && !fs::exists(states); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_TRUE(fs::exists(states)) << phase::testing::slurp(dir_ / "view.out");
    return fs::exists(states) ? bobPath(states) : std::vector<Vec3f>{};
  }
  /// Starts `command` in the background, its output in NAME.out (never the test's own pipes,
  /// which ctest waits on) and its pid in NAME.pid.
  void background(const std::string& command, const std::string& name) {
    const std::string out = (dir_ / (name + ".out")).string();
    shell("{ " + command + " >" + out + " 2>&1 </dev/null & echo $! >" +
          (dir_ / (name + ".pid")).string() + "; }");
  }
  std::string display_;
};

TEST_F(ViewDrag, TheBobFollowsTheMouseWhileTheButtonIsHeld) {
  // Where the window draws the bob at the start, from the viewer's own layout and camera.
  phase::Scene scene = phase::builtinScene("pendulum", {{"angle", 0}});
  std::vector<double> X(scene.system->dimension());
  scene.system->getState(X);
  const phase::render::OrbitCamera camera = phase::viewer::initialCamera(scene, X);
  const Vec3f bob = Vec3f(float(X[0]), float(X[1]), float(X[2]));
  const Eigen::Vector2f from = phase::viewer::windowPosition(camera, bob, kWidth, kHeight);
  const Eigen::Vector2f to = from + Eigen::Vector2f(160, 0);
  ASSERT_GT(from.x(), phase::viewer::panelWidth(kWidth));  // in the 3-D view, not the panel
  ASSERT_LT(to.x(), kWidth);
  // Where the cursor's spring pulls the bob: the point under `to` at the bob's depth.
  const float panel = phase::viewer::panelWidth(kWidth);
  const auto ray = camera.ray(to.x() - panel, to.y(), kWidth - static_cast<int>(panel), kHeight);
  const Vec3f forward = (camera.target - camera.eye()).normalized();
  const float depth = (bob - camera.eye()).dot(forward);
  const Vec3f target = ray.origin + depth / ray.direction.dot(forward) * ray.direction;
  const float reach = (target - bob).norm();
  ASSERT_GT(reach, 0.3f) << "160 pixels should be a good part of a metre";

  const auto closest = [&](const std::vector<Vec3f>& path) {
    float d = INFINITY;
    for (const auto& p : path)
      d = std::min(d, (p - target).norm());
    return d;
  };
  const auto farthest = [&](const std::vector<Vec3f>& path) {
    float d = 0;
    for (const auto& p : path)
      d = std::max(d, (p - bob).norm());
    return d;
  };
  const std::vector<Vec3f> dragged = drive(from, to, true);
  ASSERT_GT(dragged.size(), 10u);
  EXPECT_LT((dragged.front() - bob).norm(), 0.01f);
  // On its stiff spring the bob swings on a circle about the pivot, so it cannot reach the
  // cursor's point exactly; it comes within half of the distance (and moves that far).
  EXPECT_LT(closest(dragged), 0.5f * reach) << "reach " << reach;
  EXPECT_GT(farthest(dragged), 0.5f * reach);

  const std::vector<Vec3f> still = drive(from, to, false);
  ASSERT_GT(still.size(), 10u);
  std::cout << "bob at pixel (" << from.x() << ", " << from.y() << "), cursor's point " << reach
            << " m away; dragged: within " << closest(dragged) << " m of it, moved up to "
            << farthest(dragged) << " m; not dragged: moved up to " << farthest(still) << " m\n";
  EXPECT_LT(farthest(still), 0.05f * reach) << "the bob moved without a drag";
  EXPECT_GT(closest(still), 0.9f * reach);
}

}  // namespace
