#pragma once
// `phase view --record-states FILE`: the state of every frame the window shows, as CSV rows
// `t,X0,X1,...` (states.csv's layout; a scene whose particles are born and die writes rows of
// the length each frame has, under a header as wide as the first frame). Written under a
// temporary name and renamed when the window closes, so FILE is never partial.
#include <cstdio>
#include <span>
#include <string>

namespace phase::viewer {

class StateRecorder {
 public:
  /// Records nothing when `path` is empty. Throws std::invalid_argument when FILE cannot be
  /// written, naming it and why.
  explicit StateRecorder(std::string path);
  ~StateRecorder();
  StateRecorder(const StateRecorder&) = delete;
  StateRecorder& operator=(const StateRecorder&) = delete;

  void frame(double t, std::span<const double> X);
  /// Renames the finished file onto FILE; throws std::runtime_error on an I/O error.
  void commit();

 private:
  std::string path_, partial_;
  std::FILE* file_ = nullptr;
  bool headed_ = false;
  bool failed_ = false;
};

}  // namespace phase::viewer
