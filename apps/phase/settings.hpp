#pragma once
// What `phase run` and `phase compare` are asked to simulate, and its validation.
#include <memory>
#include <string>
#include <vector>

#include "phase/ode/integrate.hpp"
#include "phase/particles/physical_system.hpp"
#include "phase/particles/systems.hpp"

namespace phase::cli {

struct SimulationSettings {
  std::string system{kDefaultSystem};
  std::vector<std::string> assignments;  ///< --set name=value
  std::string integrator = "rk4";
  double dt = 1e-3;     ///< s
  double duration = 5;  ///< s
  double fps = 30;      ///< frames per simulated second
  double rtol = 1e-6;   ///< relative tolerance of adaptive integrators
  double atol = 1e-9;   ///< absolute tolerance of adaptive integrators
};

/// True when the integrator controls its step size (it then runs at rtol/atol, not dt).
bool isAdaptive(const std::string& integrator);

/// "name=value" pairs to parameters; throws UsageError for a malformed one.
Parameters parseAssignments(const std::vector<std::string>& assignments);

/// Checks the numbers and the integrator name; throws UsageError naming the first problem.
void validate(const SimulationSettings& settings);

/// The built system; throws UsageError for an unknown system or parameter or a bad value.
std::unique_ptr<PhysicalSystem> buildSystem(const SimulationSettings& settings);

/// The options integrate() gets for `method`: rtol/atol for an adaptive one, dt otherwise.
IntegrateOptions integrateOptions(const SimulationSettings& settings, const std::string& method);

/// 0, 1/fps, 2/fps, ... up to the duration, the duration itself always included.
std::vector<double> frameTimes(double duration, double fps);

}  // namespace phase::cli
