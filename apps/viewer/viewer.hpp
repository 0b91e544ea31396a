#pragma once
// `phase view`: the interactive window (GLFW + OpenGL 3.3 core + Dear ImGui) over a Session.
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "phase/scene/scene.hpp"

#include "phase/ode/stepper.hpp"

namespace phase::viewer {

struct ViewerOptions {
  /// Makes the scene afresh: at the start and on every reset.
  std::function<Scene()> build;
  std::string systemName;
  /// The run settings the window starts with (the scene's, with the command line's over them):
  /// integrator, its options (each integrator chosen in the window takes those it has), dt,
  /// rtol, atol.
  SceneSettings settings;
  int width = 1280;
  int height = 720;
  /// Scripted mode: stop after this many frames (0: run until the window is closed), each
  /// frame advancing a fixed 1/60 s of simulated time so that runs repeat exactly.
  int frames = 0;
  std::string script;        ///< see view_script.hpp
  std::string screenshot;    ///< PNG of the last frame, written on exit when not empty
  std::string recordStates;  ///< CSV of every frame's state, written on exit (state_recorder.hpp)
};

/// No window can be opened here (no display, or no OpenGL 3.3); what() is one line.
struct NoDisplay : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs the window until it is closed or the scripted frames are done; returns 0. Throws
/// NoDisplay, std::invalid_argument for a bad script, std::runtime_error otherwise.
int runViewer(const ViewerOptions& options, std::ostream& out);

}  // namespace phase::viewer
