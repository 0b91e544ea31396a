#include "viewer.hpp"

// GLFW must not pull in a GL header of its own: ours (gl.hpp) provides the 3.3 core API.
#include "gl.hpp"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "framebuffer.hpp"
#include "framing.hpp"
#include "image_file.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/particles/particle_system.hpp"
#include "renderer.hpp"
#include "session.hpp"
#include "state_recorder.hpp"
#include "system_scene.hpp"
#include "view_layout.hpp"
#include "view_script.hpp"

namespace phase::viewer {
namespace {

std::string glfwFailure;  // the last GLFW error, reported by NoDisplay

void onGlfwError(int, const char* description) {
  glfwFailure = description;
}

/// GLFW's window and library, released in order.
struct Window {
  GLFWwindow* handle = nullptr;
  Window(int width, int height, const std::string& title) {
    glfwSetErrorCallback(onGlfwError);
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((display == nullptr || *display == 0) && (wayland == nullptr || *wayland == 0)) {
      throw NoDisplay(
          "no display (DISPLAY is not set); to make a video without one, use "
          "'phase render SYSTEM --out FILE.mp4'");
    }
    if (!glfwInit()) {
      throw NoDisplay("cannot open the display (" + glfwFailure +
                      "); to make a video without one, use 'phase render SYSTEM --out FILE.mp4'");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 4);
    handle = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (handle == nullptr) {
      glfwTerminate();
      throw NoDisplay("no OpenGL 3.3 core window (" + glfwFailure +
                      "); to make a video without one, use 'phase render SYSTEM --out FILE.mp4'");
    }
    glfwMakeContextCurrent(handle);
    glfwSwapInterval(1);
    // A key pressed and released between two frames still reads as pressed once (Escape).
    glfwSetInputMode(handle, GLFW_STICKY_KEYS, GLFW_TRUE);
  }
  ~Window() {
    glfwDestroyWindow(handle);
    // No glfwTerminate: it unloads libGL and Mesa's driver, and LeakSanitizer then reports
    // their process-lifetime allocations from unknown (unloaded) modules that no suppression
    // can name. The process ends right after the window closes.
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
};

/// Dear ImGui's context and its GLFW and OpenGL 3 backends.
struct Gui {
  explicit Gui(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsLight();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~Gui() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  Gui(const Gui&) = delete;
  Gui& operator=(const Gui&) = delete;
};

/// Mouse handling in the 3-D view: drag a particle (left button on it), orbit (left button
/// elsewhere, or right button), zoom (wheel).
struct MouseState {
  bool orbiting = false;
  double lastX = 0, lastY = 0;
  float dragDepth = 0;  // the dragged particle stays at this distance along the view
};

class ViewerLoop {
 public:
  ViewerLoop(const ViewerOptions& options, std::ostream& out)
      : options_(options),
        out_(out),
        recorder_(options.recordStates),
        window_(options.width, options.height, "phase view: " + options.systemName),
        gui_(window_.handle),
        session_(options.build, options.settings),
        script_(parseViewScript(options.script)) {
    radius_ = render::sceneOf(session_.system(), session_.state()).pointRadius;
    camera_ = initialCamera(session_.scene(), session_.state());
    home_ = camera_;
    for (const auto& info : stepperInfos())
      integrators_.push_back(info.name);
  }

  int run() {
    auto last = std::chrono::steady_clock::now();
    while (!glfwWindowShouldClose(window_.handle)) {
      glfwPollEvents();
      const auto now = std::chrono::steady_clock::now();
      const double realDt = std::min(std::chrono::duration<double>(now - last).count(), 0.1);
      last = now;
      runScript();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      handleMouse();
      // Escape closes the window, unless a widget of the panel has the keyboard.
      if (!ImGui::GetIO().WantCaptureKeyboard &&
          glfwGetKey(window_.handle, GLFW_KEY_ESCAPE) == GLFW_PRESS)
        glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
      simulate(options_.frames > 0 ? 1.0 / 60 : realDt);
      recorder_.frame(session_.t, session_.state());
      drawPanel();
      ImGui::Render();
      int width = 0, height = 0;
      glfwGetFramebufferSize(window_.handle, &width, &height);
      if (const render::Viewport view = viewport(width, height); view.width > 0 && height > 0) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        renderer_.draw(scene(), camera_, view);
      }
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      ++frame_;
      if (options_.frames > 0 && frame_ >= options_.frames) {
        if (!options_.screenshot.empty()) screenshot(width, height);
        break;
      }
      glfwSwapBuffers(window_.handle);
    }
    recorder_.commit();
    fmt::print(out_, "phase view: {} frames, t = {:.4g} s, {} steps, integrator {}{}\n", frame_,
               session_.t, session_.steps, session_.settings().integrator,
               session_.divergence.empty() ? "" : "; " + session_.divergence);
    return 0;
  }

 private:
  /// The 3-D view's part of a width x height framebuffer: right of the panel. The framebuffer
  /// may have more pixels than the window has coordinates (a high-density display).
  render::Viewport viewport(int width, int height) const {
    int w = 0, h = 0;
    glfwGetWindowSize(window_.handle, &w, &h);
    if (w <= 0) return {};
    const int left = static_cast<int>(
        std::lround(panelWidth(w) * static_cast<float>(width) / static_cast<float>(w)));
    return {left, 0, width - left, height};
  }

  render::Scene scene() const {
    render::Scene s = render::sceneOf(session_.system(), session_.state(), radius_);
    render::addColliders(session_.scene(), session_.t, s);
    render::addSmoke(session_.scene(), session_.t, s);
    s.showMeshParticles = showParticles_;
    if (CursorSpring* cursor = session_.cursor(); cursor != nullptr && cursor->active()) {
      s.highlighted = static_cast<int>(cursor->particle());
      const auto index = static_cast<std::uint32_t>(s.points.size() + s.anchors.size());
      s.anchors.push_back(cursor->anchor().cast<float>());
      s.lines.push_back({static_cast<std::uint32_t>(cursor->particle()), index});
    }
    return s;
  }

  void simulate(double realDt) {
    if (paused_) return;
    const std::uint64_t before = session_.totalEvaluations();
    const double simulated = realDt * slowMotion_;
    // At most as many steps as a frame can afford: a tiny dt slows the motion, not the window.
    session_.advance(simulated, 20000);
    evaluationsPerFrame_ = session_.totalEvaluations() - before;
    speed_ = realDt > 0 ? simulated / realDt : 0;
  }

  void runScript() {
    for (const ScriptAction& a : script_) {
      if (a.frame != frame_) continue;
      if (a.action == "integrator") {
        session_.setIntegrator(a.value);
        fmt::print(out_, "frame {}: integrator {}{}\n", frame_, a.value,
                   session_.errorControlled() ? " (error-controlled)" : "");
      } else if (a.action == "dt") {
        session_.setDt(std::stod(a.value));
      } else if (a.action == "rtol") {
        session_.setTolerances(std::stod(a.value), session_.settings().atol);
      } else if (a.action == "atol") {
        session_.setTolerances(session_.settings().rtol, std::stod(a.value));
      } else if (a.action == "pause") {
        paused_ = true;
      } else if (a.action == "resume") {
        paused_ = false;
      } else if (a.action == "step") {
        session_.singleStep();
      } else if (a.action == "reset") {
        session_.reset();
      } else if (a.action == "wind") {
        session_.setWind(a.value == "on");
      }
    }
  }

  void handleMouse() {
    ImGuiIO& io = ImGui::GetIO();
    double x = 0, y = 0;
    glfwGetCursorPos(window_.handle, &x, &y);
    int w = 0, h = 0;
    glfwGetWindowSize(window_.handle, &w, &h);
    // From here on x and w are the 3-D view's, right of the panel.
    const float panel = panelWidth(w);
    x -= panel;
    w -= static_cast<int>(panel);
    if (w <= 0 || h <= 0) return;
    CursorSpring* cursor = session_.cursor();
    const bool left = glfwGetMouseButton(window_.handle, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(window_.handle, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (!io.WantCaptureMouse && io.MouseWheel != 0) camera_.zoom(std::pow(0.9f, io.MouseWheel));

    if (!left && !right) {
      if (cursor != nullptr) cursor->release();
      mouse_.orbiting = false;
    } else if (!io.WantCaptureMouse && !mouse_.orbiting &&
               (cursor == nullptr || !cursor->active())) {
      // A press: grab the particle under the cursor, or start orbiting.
      const int picked = left && cursor != nullptr ? pick(x, y, w, h) : -1;
      if (picked >= 0) {
        const render::Vec3f p = render::sceneOf(session_.system(), session_.state()).points[picked];
        mouse_.dragDepth = (p - camera_.eye()).dot((camera_.target - camera_.eye()).normalized());
        cursor->grab(static_cast<std::size_t>(picked), p.cast<double>());
      } else {
        mouse_.orbiting = true;
      }
    } else if (mouse_.orbiting) {
      camera_.orbit(-0.3f * static_cast<float>(x - mouse_.lastX),
                    0.3f * static_cast<float>(y - mouse_.lastY));
    }
    if (cursor != nullptr && cursor->active()) {
      // The anchor follows the cursor on the plane facing the camera through the particle.
      const render::Ray ray = camera_.ray(static_cast<float>(x), static_cast<float>(y), w, h);
      const render::Vec3f forward = (camera_.target - camera_.eye()).normalized();
      const float along = mouse_.dragDepth / std::max(ray.direction.dot(forward), 1e-3f);
      cursor->moveTo((ray.origin + along * ray.direction).cast<double>());
    }
    mouse_.lastX = x;  // both in view coordinates, so orbiting sees only their difference
    mouse_.lastY = y;
  }

  /// The particle drawn nearest the cursor within 20 pixels, or -1.
  int pick(double x, double y, int w, int h) const {
    const render::Scene s = render::sceneOf(session_.system(), session_.state(), radius_);
    int best = -1;
    float bestDistance = 20;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (i < s.pinned.size() && s.pinned[i]) continue;
      const Eigen::Vector3f p = camera_.toScreen(s.points[i], w, h);
      if (p.z() > 1) continue;
      const float d = std::hypot(p.x() - static_cast<float>(x), p.y() - static_cast<float>(y));
      if (d < bestDistance) bestDistance = d, best = static_cast<int>(i);
    }
    return best;
  }

  void drawPanel() {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(panelWidth(static_cast<int>(display.x)), display.y));
    ImGui::Begin("phase", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::Text("t = %.3f s   step %llu", session_.t,
                static_cast<unsigned long long>(session_.steps));
    ImGui::Text("%llu evaluations/frame   %.2fx real time",
                static_cast<unsigned long long>(evaluationsPerFrame_), paused_ ? 0.0 : speed_);
    const std::string& integrator = session_.settings().integrator;
    if (ImGui::BeginCombo("integrator", integrator.c_str())) {
      for (const auto& name : integrators_) {
        if (ImGui::Selectable(name.c_str(), name == integrator)) session_.setIntegrator(name);
      }
      ImGui::EndCombo();
    }
    stepControls();
    if (session_.errorControlled())
      ImGui::TextDisabled("error-controlled: one phase::integrate per frame");
    ImGui::SliderFloat("slow motion", &slowMotion_, 0.02f, 1.0f, "%.2fx",
                       ImGuiSliderFlags_Logarithmic);
    if (ImGui::Button(paused_ ? "run" : "pause")) paused_ = !paused_;
    ImGui::SameLine();
    if (ImGui::Button("step")) {
      paused_ = true;
      session_.singleStep();
    }
    ImGui::SameLine();
    if (ImGui::Button("reset")) session_.reset();
    ImGui::SameLine();
    if (ImGui::Button("camera")) camera_ = home_;
    ImGui::BeginDisabled(!session_.hasWind());
    bool windOn = session_.windOn();
    if (ImGui::Checkbox("wind", &windOn)) session_.setWind(windOn);
    ImGui::EndDisabled();
    if (!session_.hasWind() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("wind acts on particles; this system has none");
    ImGui::SameLine();
    ImGui::Checkbox("particles", &showParticles_);  // a dot on each cloth particle

    if (!session_.divergence.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.8f, 0.1f, 0.1f, 1));
      ImGui::TextWrapped("%s", session_.divergence.c_str());
      ImGui::PopStyleColor();
      if (ImGui::Button("reset the state")) session_.reset();
    }

    plot("kinetic", &EnergySample::kinetic);
    plot("potential", &EnergySample::potential);
    plot("total", &EnergySample::total);
    ImGui::PushTextWrapPos(0);  // the narrow panel of a small window wraps it
    ImGui::TextDisabled("drag a particle: left button; orbit: drag; zoom: wheel; quit: Esc");
    ImGui::PopTextWrapPos();
    ImGui::End();
  }

  /// dt for a method that takes fixed steps; rtol and atol for one that controls its step.
  void stepControls() {
    const bool controlled = session_.errorControlled();
    ImGui::BeginDisabled(controlled);
    float dt = static_cast<float>(session_.settings().dt);
    if (ImGui::SliderFloat("dt (s)", &dt, 1e-5f, 0.05f, "%.5f", ImGuiSliderFlags_Logarithmic))
      session_.setDt(dt);
    ImGui::EndDisabled();
    if (controlled && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("an adaptive method chooses its own steps from rtol and atol");
    ImGui::BeginDisabled(!controlled);
    // Sliders over the exponents: tolerances span many decades.
    float rtolExponent = static_cast<float>(std::log10(session_.settings().rtol));
    float atolExponent = static_cast<float>(std::log10(session_.settings().atol));
    const bool rtolChanged = ImGui::SliderFloat("log10 rtol", &rtolExponent, -12, -1, "%.1f");
    const bool atolChanged = ImGui::SliderFloat("log10 atol", &atolExponent, -14, -1, "%.1f");
    if (rtolChanged || atolChanged)
      session_.setTolerances(std::pow(10.0, rtolExponent), std::pow(10.0, atolExponent));
    ImGui::EndDisabled();
    if (!controlled && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
      ImGui::SetTooltip(session_.adaptive()
                            ? "colliders or emitters act between steps: every method takes "
                              "fixed steps of dt here"
                            : "tolerances steer adaptive methods; this one takes fixed steps");
    }
  }

  void plot(const char* label, float EnergySample::*field) {
    values_.clear();
    for (const auto& sample : session_.history)
      values_.push_back(sample.*field);
    ImGui::PlotLines(label, values_.data(), static_cast<int>(values_.size()), 0,
                     values_.empty() ? nullptr : fmt::format("{:.4g} J", values_.back()).c_str(),
                     FLT_MAX, FLT_MAX, ImVec2(0, 50));
  }

  void screenshot(int width, int height) {
    render::Image image{width, height, {}};
    std::vector<std::uint8_t> bottomUp(static_cast<std::size_t>(width) * height * 3);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
    const auto row = static_cast<std::size_t>(width) * 3;
    image.rgb.resize(bottomUp.size());
    for (int y = 0; y < height; ++y)
      std::copy_n(bottomUp.data() + static_cast<std::size_t>(height - 1 - y) * row, row,
                  image.rgb.data() + static_cast<std::size_t>(y) * row);
    const std::string partial = options_.screenshot + ".partial.png";
    if (!render::writePng(image, partial) ||
        std::rename(partial.c_str(), options_.screenshot.c_str()) != 0) {
      std::remove(partial.c_str());
      throw std::runtime_error("cannot write the screenshot " + options_.screenshot);
    }
    fmt::print(out_, "screenshot: {}\n", options_.screenshot);
  }

  const ViewerOptions& options_;
  std::ostream& out_;
  StateRecorder recorder_;  // before the window: a file that cannot be written opens none
  Window window_;
  Gui gui_;
  render::Renderer renderer_;
  Session session_;
  std::vector<ScriptAction> script_;
  std::vector<std::string> integrators_;
  render::OrbitCamera camera_, home_;
  MouseState mouse_;
  float radius_ = 0.05f;
  float slowMotion_ = 1;
  bool paused_ = false;
  bool showParticles_ = false;
  int frame_ = 0;
  std::uint64_t evaluationsPerFrame_ = 0;
  double speed_ = 0;
  std::vector<float> values_;
};

}  // namespace

int runViewer(const ViewerOptions& options, std::ostream& out) {
  ViewerLoop loop(options, out);
  return loop.run();
}

}  // namespace phase::viewer
