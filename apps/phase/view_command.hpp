#pragma once
// `phase view [SYSTEM]`: the interactive viewer. Without a display it fails with exit code 2
// and one line suggesting `phase render`: nothing ran, as with bad input.
#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <string>

#include "settings.hpp"
#include "simulation_options.hpp"

namespace phase::cli {

class ViewCommand {
 public:
  explicit ViewCommand(CLI::App& app);
  bool parsed() const { return command_->parsed(); }
  int run(std::ostream& out);

 private:
  CLI::App* command_;
  SimulationSettings simulation_;
  std::unique_ptr<SimulationOptions> options_;
  int width_ = 1280, height_ = 720, frames_ = 0;
  std::string script_, screenshot_, recordStates_;
};

}  // namespace phase::cli
