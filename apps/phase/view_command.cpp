#include "view_command.hpp"

#include "commands.hpp"
#include "errors.hpp"
#include "view_script.hpp"
#include "viewer.hpp"

namespace phase::cli {

ViewCommand::ViewCommand(CLI::App& app) {
  command_ = app.add_subcommand("view", "interactive window: switch integrators while it runs");
  options_ = std::make_unique<SimulationOptions>(*command_, simulation_);
  command_->add_option("--width", width_, "window width")->capture_default_str();
  command_->add_option("--height", height_, "window height")->capture_default_str();
  command_->add_option("--frames", frames_, "scripted: quit after N frames of 1/60 s (0: never)");
  command_->add_option("--script", script_,
                       "scripted actions ACTION[=VALUE]@FRAME, e.g. integrator=euler@10,reset@30");
  command_->add_option("--screenshot", screenshot_, "scripted: PNG of the last frame");
  command_->add_option("--record-states", recordStates_,
                       "write every frame's state to FILE (CSV: t,X0,X1,...) when the window "
                       "closes");
}

int ViewCommand::run(std::ostream& out) {
  // A bad system, scene file or parameter is reported before any window opens.
  const Scene scene = loadSimulation(simulation_);
  if (width_ < 64 || height_ < 64) throw UsageError("--width and --height must be >= 64");
  if (frames_ < 0) throw UsageError("--frames must be >= 0");
  if (!screenshot_.empty() && frames_ == 0) throw UsageError("--screenshot needs --frames N");
  try {
    (void)viewer::parseViewScript(script_);  // before any window opens
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  viewer::ViewerOptions options;
  // Reset rebuilds the whole scene, so emitters start their sequence over as well.
  const SimulationSettings settings = simulation_;
  options.build = [settings] { return loadSimulation(settings); };
  options.systemName = scene.source;
  options.settings = scene.settings;
  options.width = width_;
  options.height = height_;
  options.frames = frames_;
  options.script = script_;
  options.screenshot = screenshot_;
  options.recordStates = recordStates_;
  try {
    return viewer::runViewer(options, out);
  } catch (const viewer::NoDisplay& e) {
    throw UsageError(e.what());
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace phase::cli
