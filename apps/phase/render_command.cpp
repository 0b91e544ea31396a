#include "render_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "frame_sink.hpp"
#include "offscreen_context.hpp"
#include "phase/scene/run_scene.hpp"
#include "renderer.hpp"
#include "system_scene.hpp"

namespace phase::cli {
namespace {

void validate(const RenderSettings& r) {
  if (r.out.empty()) throw UsageError("--out FILE is required (FILE.mp4, FILE.gif or a folder)");
  if (r.width < 16 || r.width > 8192 || r.height < 16 || r.height > 8192) {
    throw UsageError(
        fmt::format("--width and --height must be in [16, 8192], got {}x{}", r.width, r.height));
  }
  if (!std::isfinite(r.azimuth) || !std::isfinite(r.elevation) || std::abs(r.elevation) >= 90) {
    throw UsageError("--azimuth must be finite and --elevation inside (-90, 90) degrees");
  }
  if (!std::isfinite(r.distance) || r.distance < 0) {
    throw UsageError("--distance must be finite and >= 0 (0: frame the whole motion)");
  }
  if (r.samples < 1 || r.samples > 16) throw UsageError("--samples must be in [1, 16]");
}

}  // namespace

RenderCommand::RenderCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "render", "simulate a system and render it offscreen to FILE.mp4, FILE.gif or PNG frames");
  options_ = std::make_unique<SimulationOptions>(*command_, simulation_);
  command_->add_option("--out,-o", render_.out, "FILE.mp4, FILE.gif, or a folder for PNG frames");
  command_->add_option("--width", render_.width, "image width in pixels")->capture_default_str();
  command_->add_option("--height", render_.height, "image height in pixels")->capture_default_str();
  command_->add_option("--azimuth", render_.azimuth, "camera degrees about the vertical")
      ->capture_default_str();
  command_->add_option("--elevation", render_.elevation, "camera degrees above the horizontal")
      ->capture_default_str();
  command_->add_option("--distance", render_.distance, "camera distance in m (0: fit the motion)")
      ->capture_default_str();
  command_->add_option("--samples", render_.samples, "antialiasing samples per pixel")
      ->capture_default_str();
  addQuietFlag(*command_, quiet_);
}

int RenderCommand::run(std::ostream& out, const ProgressOptions& progressOptions) {
  validate(render_);
  Scene scene = loadSimulation(simulation_);
  const std::filesystem::path target(render_.out);
  const FrameSinkKind kind = frameSinkKind(target, render_.width, render_.height);
  if (!target.parent_path().empty() && !std::filesystem::is_directory(target.parent_path())) {
    prepareOutputFolder(target.parent_path());
  }

  // The whole motion first: a run that diverges writes nothing, and the camera can frame it.
  // Each frame's drawable data is taken while the system has that frame's particles (smoke
  // changes their number as it runs).
  std::vector<render::Scene> drawn;
  ProgressOptions quietOr = progressOptions;
  quietOr.quiet = quietOr.quiet || quiet_;
  Progress progress(quietOr);
  progress.start("simulating", scene.settings.duration, plannedSteps(scene),
                 IntegrateOptions{}.maxSteps);
  const SceneRunResult result = runScene(
      scene,
      [&](double t, std::span<const double> X) {
        drawn.push_back(render::sceneOf(*scene.system, X));
        render::addColliders(scene, t, drawn.back());
      },
      [&](double t) { progress.step(t); });
  progress.clear();
  if (!result.ok()) throw RunFailure(result.message);
  const SceneSettings& settings = scene.settings;

  std::unique_ptr<render::OffscreenContext> context;
  try {
    context = std::make_unique<render::OffscreenContext>();
  } catch (const std::runtime_error& e) {
    throw RunFailure(e.what());
  }
  render::Renderer renderer;
  render::Framebuffer framebuffer(render_.width, render_.height, render_.samples);

  // The first frame's particle size for every frame, so the spheres keep their size (a scene
  // that starts empty, like smoke, takes the first frame that has particles).
  float radius = 0;
  for (const auto& frame : drawn) {
    if (radius == 0 && !frame.points.empty()) radius = frame.pointRadius;
  }
  render::Vec3f lo = render::Vec3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
  for (auto& frame : drawn) {
    if (radius > 0) frame.pointRadius = radius;
    render::growBounds(frame, lo, hi);
    for (const auto& sphere : frame.spheres) {  // a moving ball stays in the picture too
      lo = lo.cwiseMin(sphere.center - render::Vec3f::Constant(sphere.radius));
      hi = hi.cwiseMax(sphere.center + render::Vec3f::Constant(sphere.radius));
    }
  }
  render::OrbitCamera camera = render::frameBox(lo, hi, render_.azimuth, render_.elevation);
  if (render_.distance > 0) camera.distance = render_.distance;

  auto sink = makeFrameSink(kind, target, render_.width, render_.height, settings.fps);
  const auto start = std::chrono::steady_clock::now();
  for (const auto& frame : drawn) {
    renderer.draw(frame, camera, render_.width, render_.height);
    sink->add(framebuffer.read());
  }
  const double drawing =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sink->commit();
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  fmt::print(out, "phase render: {}, {}, dt = {} s, {} frames of {}x{} at {} fps ({})\n",
             scene.source, settings.integrator, settings.dt, drawn.size(), render_.width,
             render_.height, settings.fps, context->rendererName());
  fmt::print(out, "  {:.1f} ms per frame drawn and read back, {:.2f} s in all with encoding\n",
             1e3 * drawing / static_cast<double>(drawn.size()), total);
  fmt::print(out, "  wrote {}\n", target.string());
  return 0;
}

}  // namespace phase::cli
