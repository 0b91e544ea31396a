#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <cmath>
#include <iostream>

#include "phase/ode/stepper.hpp"
#include "phase/scene/scene.hpp"

namespace phase::cli {
namespace {

constexpr double kRedrawInterval = 0.1;  // s: at most ten lines a second
constexpr double kFirstDraw = 0.25;      // s: a run shorter than this shows no line at all
constexpr double kTimedSteps = 1.0;      // s of steps timed before the step-limit estimate

}  // namespace

ProgressOptions stderrProgress(std::ostream& err) {
  ProgressOptions o;
  o.err = &err;
  o.terminal = &err == &std::cerr && ::isatty(STDERR_FILENO) == 1;
  if (o.terminal) {
    winsize size{};
    if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0) o.columns = size.ws_col;
  }
  return o;
}

void addQuietFlag(CLI::App& command, bool& quiet) {
  command.add_flag("--quiet,-q", quiet,
                   "no progress line on a terminal, no warning of a run's step count");
}

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds)) return "forever";
  if (seconds < 9.95) return fmt::format("{:.1f} s", std::max(seconds, 0.0));
  if (seconds < 59.5) return fmt::format("{:.0f} s", seconds);
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole < 3600) return fmt::format("{} min {:02d} s", whole / 60, whole % 60);
  if (whole < 86400) return fmt::format("{} h {:02d} min", whole / 3600, whole % 3600 / 60);
  const double days = seconds / 86400;
  if (days < 365) return fmt::format("{:.1f} days", days);
  return fmt::format("{:.3g} years", days / 365.25);
}

std::string progressLine(const std::string& label, double t, double duration, double elapsed,
                         double toLimit) {
  std::string line = label.empty() ? "" : label + "  ";
  line += fmt::format("t = {:.4g} s of {} s", t, duration);
  if (duration > 0) line += fmt::format("  {:.1f}%", 100 * std::min(t / duration, 1.0));
  if (elapsed > 0 && t > 0) {
    line += fmt::format("  {:.3g}x real time", t / elapsed);
    if (toLimit >= 0) {
      line += "  step limit in about " + formatDuration(toLimit);
    } else {
      line += "  about " + formatDuration(elapsed * std::max(duration - t, 0.0) / t) + " left";
    }
  }
  return line;
}

double plannedSteps(const Scene& scene) {
  const SceneSettings& s = scene.settings;
  if (isAdaptive(s.integrator) && !scene.actsBetweenSteps()) return 0;
  return std::ceil(s.duration / s.dt);
}

Progress::Progress(const ProgressOptions& options, Clock clock)
    : options_(options), clock_(std::move(clock)) {}

Progress::~Progress() {
  clear();
}

void Progress::start(std::string label, double duration, double planned, std::uint64_t limit) {
  clear();
  label_ = std::move(label);
  duration_ = duration;
  planned_ = planned;
  limit_ = limit;
  steps_ = sinceCheck_ = 0;
  stride_ = 1;
  begin_ = lastCheck_ = clock_();
  lastDraw_ = -1;
  estimatePending_ = false;
  if (options_.quiet || options_.err == nullptr || limit == 0 || planned <= limit) return;
  // The run stops with "too many steps" at the limit: said now, not after it.
  fmt::print(*options_.err,
             "phase: {}{:.3g} steps planned (duration / dt), more than the {:.3g} a run may take: "
             "it will stop at t = {:.4g} s with 'too many steps'\n",
             label_.empty() ? "" : label_ + ": ", planned, static_cast<double>(limit),
             duration * static_cast<double>(limit) / planned);
  options_.err->flush();
  estimatePending_ = true;
}

void Progress::check(double t) {
  steps_ += sinceCheck_;
  sinceCheck_ = 0;
  const double now = clock_();
  // About a hundred clock reads a second, whatever a step costs.
  const double sinceLast = now - lastCheck_;
  lastCheck_ = now;
  if (sinceLast < 0.005) {
    stride_ *= 2;
  } else if (sinceLast > 0.02 && stride_ > 1) {
    stride_ /= 2;
  }
  const double elapsed = now - begin_;
  if (estimatePending_ && elapsed >= kTimedSteps) announceEstimate(now);
  if (!options_.terminal || options_.quiet || options_.err == nullptr) return;
  if (elapsed < kFirstDraw || (lastDraw_ >= 0 && now - lastDraw_ < kRedrawInterval)) return;
  lastDraw_ = now;
  double toLimit = -1;
  if (limit_ > 0 && planned_ > static_cast<double>(limit_) && steps_ > 0) {
    toLimit = elapsed / static_cast<double>(steps_) * static_cast<double>(limit_ - steps_);
  }
  draw(progressLine(label_, t, duration_, elapsed, toLimit));
}

void Progress::announceEstimate(double now) {
  estimatePending_ = false;
  if (steps_ == 0) return;
  const double perStep = (now - begin_) / static_cast<double>(steps_);
  clear();
  fmt::print(*options_.err,
             "phase: {}the first {} steps took {:.3g} s ({:.3g} s a step): the {:.3g} steps of "
             "the limit take about {}; all {:.3g} planned would take about {}\n",
             label_.empty() ? "" : label_ + ": ", steps_, now - begin_, perStep,
             static_cast<double>(limit_), formatDuration(perStep * static_cast<double>(limit_)),
             planned_, formatDuration(perStep * planned_));
  options_.err->flush();
}

void Progress::draw(const std::string& line) {
  std::string text = line;
  // A line wider than the terminal would wrap, and '\r' would not return to its start.
  if (options_.columns > 1 && text.size() >= static_cast<std::size_t>(options_.columns))
    text.resize(static_cast<std::size_t>(options_.columns) - 1);
  std::string out = "\r" + text;
  if (shown_ > text.size()) out.append(shown_ - text.size(), ' ');
  shown_ = text.size();
  *options_.err << out << std::flush;
}

void Progress::clear() {
  if (shown_ == 0 || options_.err == nullptr) return;
  *options_.err << '\r' << std::string(shown_, ' ') << '\r' << std::flush;
  shown_ = 0;
}

}  // namespace phase::cli
