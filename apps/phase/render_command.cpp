#include "render_command.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "frame_sink.hpp"
#include "framing.hpp"
#include "image_file.hpp"
#include "offscreen_context.hpp"
#include "phase/scene/run_scene.hpp"
#include "renderer.hpp"
#include "system_scene.hpp"

namespace phase::cli {
namespace {

void validate(const RenderSettings& r) {
  if (r.out.empty()) {
    throw UsageError("--out FILE is required (FILE.mp4, FILE.gif, FILE.png or a folder)");
  }
  if (r.width < 16 || r.width > 8192 || r.height < 16 || r.height > 8192) {
    throw UsageError(
        fmt::format("--width and --height must be in [16, 8192], got {}x{}", r.width, r.height));
  }
  if (!std::isfinite(r.azimuth) || !std::isfinite(r.elevation) || std::abs(r.elevation) >= 90) {
    throw UsageError("--azimuth must be finite and --elevation inside (-90, 90) degrees");
  }
  if (!std::isfinite(r.distance) || r.distance < 0) {
    throw UsageError("--distance must be finite and >= 0 (0: frame the scene at the start)");
  }
  if (r.samples < 1 || r.samples > 16) throw UsageError("--samples must be in [1, 16]");
}

bool isPng(const std::filesystem::path& out) {
  std::string extension = out.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png";
}

/// The one frame of `--out FILE.png`, written under a temporary name and renamed.
void writeSinglePng(const render::Image& image, const std::filesystem::path& target) {
  const std::string bytes = render::encodePng(image);
  if (bytes.empty()) throw RunFailure("could not encode '" + target.string() + "' as PNG");
  AtomicFile file(target);
  file.write(bytes);
  file.commit();
}

}  // namespace

RenderCommand::RenderCommand(CLI::App& app) {
  command_ = app.add_subcommand(
      "render",
      "simulate a system and render it offscreen to FILE.mp4, FILE.gif, PNG frames, or its "
      "last frame to FILE.png");
  options_ = std::make_unique<SimulationOptions>(*command_, simulation_);
  command_->add_option("--out,-o", render_.out,
                       "FILE.mp4, FILE.gif, a folder for PNG frames, or FILE.png for the frame at "
                       "the end of --duration");
  command_->add_option("--width", render_.width, "image width in pixels")->capture_default_str();
  command_->add_option("--height", render_.height, "image height in pixels")->capture_default_str();
  azimuthOption_ =
      command_
          ->add_option("--azimuth", render_.azimuth,
                       "camera degrees about the vertical (given, it turns a scene's [camera] too)")
          ->capture_default_str();
  elevationOption_ = command_
                         ->add_option("--elevation", render_.elevation,
                                      "camera degrees above the horizontal (likewise)")
                         ->capture_default_str();
  distanceOption_ =
      command_
          ->add_option(
              "--distance", render_.distance,
              "camera distance in m (0: the scene's [camera], or frame the scene at the start)")
          ->capture_default_str();
  command_->add_flag("--show-particles", render_.showParticles,
                     "draw a dot on every particle of a cloth too (pinned ones always have one)");
  command_->add_option("--samples", render_.samples, "antialiasing samples per pixel")
      ->capture_default_str();
  addQuietFlag(*command_, quiet_);
}

int RenderCommand::run(std::ostream& out, const ProgressOptions& progressOptions) {
  validate(render_);
  Scene scene = loadSimulation(simulation_);
  const std::filesystem::path target(render_.out);
  const bool single = isPng(target);
  const FrameSinkKind kind =
      single ? FrameSinkKind::pngFolder : frameSinkKind(target, render_.width, render_.height);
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
        render::addSmoke(scene, t, drawn.back());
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
  // Smoke in half floats, so that its faint sprites add up exactly; bytes are faster.
  const bool smoky = std::any_of(drawn.begin(), drawn.end(), [](const render::Scene& f) {
    return !f.smokeAge.empty() || !f.sprites.empty();
  });
  render::Framebuffer framebuffer(render_.width, render_.height, render_.samples, smoky);

  // The first frame's particle size for every frame, so the spheres keep their size (a scene
  // that starts empty, like smoke, takes the first frame that has particles).
  float radius = 0;
  for (const auto& frame : drawn) {
    if (radius == 0 && !frame.points.empty()) radius = frame.pointRadius;
  }
  for (auto& frame : drawn) {
    if (radius > 0) frame.pointRadius = radius;
    frame.showMeshParticles = render_.showParticles;
  }
  // The scene file's [camera], or the scene framed as it starts; flags given turn either.
  render::OrbitCamera camera =
      render::startCamera(scene, drawn.front(), render_.azimuth, render_.elevation);
  if (azimuthOption_->count() > 0) camera.azimuth = render_.azimuth;
  if (elevationOption_->count() > 0) camera.elevation = render_.elevation;
  if (distanceOption_->count() > 0 && render_.distance > 0) camera.distance = render_.distance;

  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<FrameSink> sink;
  if (single) {
    renderer.draw(drawn.back(), camera, render_.width, render_.height);
    writeSinglePng(framebuffer.read(), target);
  } else {
    sink = makeFrameSink(kind, target, render_.width, render_.height, settings.fps);
    for (const auto& frame : drawn) {
      renderer.draw(frame, camera, render_.width, render_.height);
      sink->add(framebuffer.read());
    }
  }
  const std::size_t framesDrawn = single ? 1 : drawn.size();
  const double drawing =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (sink) sink->commit();
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  fmt::print(out, "phase render: {}, {}, dt = {} s, {} frames of {}x{} at {} fps ({})\n",
             scene.source, settings.integrator, settings.dt, framesDrawn, render_.width,
             render_.height, settings.fps, context->rendererName());
  fmt::print(out, "  {:.1f} ms per frame drawn and read back, {:.2f} s in all with encoding\n",
             1e3 * drawing / static_cast<double>(framesDrawn), total);
  fmt::print(out, "  wrote {}\n", target.string());
  return 0;
}

}  // namespace phase::cli
