// The one check of a scene's run settings, and the command line's overrides applied over them.
#include <cmath>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"
#include "phase/scene/scene.hpp"

namespace phase {
namespace {

void requirePositive(double value, const char* name, const char* what) {
  if (!std::isfinite(value) || value <= 0) {
    throw SettingError(name, std::string("must be ") + what + ", got " + formatNumber(value));
  }
}

}  // namespace

void checkSettings(const SceneSettings& s) {
  requirePositive(s.dt, "dt", "a positive finite step in seconds");
  if (!std::isfinite(s.duration) || s.duration < 0) {
    throw SettingError("duration",
                       "must be finite and not negative, got " + formatNumber(s.duration));
  }
  requirePositive(s.fps, "fps", "positive and finite");
  requirePositive(s.rtol, "rtol", "a positive finite tolerance");
  requirePositive(s.atol, "atol", "a positive finite tolerance");
  if (s.threads < 0) {
    throw SettingError("threads", "must be a whole number >= 1, got " + std::to_string(s.threads));
  }
  if (s.maxStepSplits < 0 || s.maxStepSplits > 30) {
    throw SettingError("max_step_splits", "must be a whole number from 0 to 30, got " +
                                              std::to_string(s.maxStepSplits));
  }
  (void)makeStepper(s.integrator, s.options);  // the name, and the options it has
  // Named as the command line's flag, the only way a bad voxel size gets past the scene reader.
  requirePositive(s.volume.voxelSize, "voxel-size", "a positive finite length in metres");
  if (!(s.volume.kernelRadius >= 1 && s.volume.kernelRadius <= 8)) {
    throw SettingError("kernel_radius", "must be between 1 and 8 voxels, got " +
                                            formatNumber(s.volume.kernelRadius));
  }
}

void applyOverrides(SceneSettings& s, const SettingsOverrides& o) {
  if (o.integrator && *o.integrator != s.integrator) {
    s.integrator = *o.integrator;
    s.options = {};
  }
  s.options.merge(o.options);
  if (o.dt) s.dt = *o.dt;
  if (o.rtol) s.rtol = *o.rtol;
  if (o.atol) s.atol = *o.atol;
  if (o.duration) s.duration = *o.duration;
  if (o.fps) s.fps = *o.fps;
  if (o.threads) s.threads = *o.threads;
  if (o.output) s.output = *o.output;
  if (o.voxelSize) s.volume.voxelSize = *o.voxelSize;
  checkSettings(s);
}

}  // namespace phase
