#pragma once
// `phase render [SYSTEM] --out FILE`: the system simulated, then drawn frame by frame on an
// offscreen OpenGL context into an MP4, a GIF or a folder of PNG frames, or its last frame (at
// the end of --duration) into one PNG file. Needs no display.
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <string>

#include "progress.hpp"
#include "settings.hpp"
#include "simulation_options.hpp"

namespace phase::cli {

struct RenderSettings {
  std::string out;
  int width = 640;
  int height = 360;
  float azimuth = 20;          ///< degrees about the vertical axis
  float elevation = 15;        ///< degrees above the horizontal
  float distance = 0;          ///< m from the target; 0: frame the scene at the start
  int samples = 4;             ///< antialiasing samples per pixel
  bool showParticles = false;  ///< a dot on every particle of a cloth too
};

class RenderCommand {
 public:
  /// Registers the subcommand and its options on `app`.
  explicit RenderCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  /// `progress`: where the progress line goes (progress.hpp); --quiet silences it.
  int run(std::ostream& out, const ProgressOptions& progress = {});

 private:
  CLI::App* command_;
  SimulationSettings simulation_;
  std::unique_ptr<SimulationOptions> options_;
  RenderSettings render_;
  // Given on the command line, they turn the scene file's [camera] about its target.
  CLI::Option *azimuthOption_ = nullptr, *elevationOption_ = nullptr, *distanceOption_ = nullptr;
  bool quiet_ = false;
};

}  // namespace phase::cli
