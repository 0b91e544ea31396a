// `phase run`: simulate one system and write DIR/states.csv and DIR/energy.csv.
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <filesystem>

#include "atomic_file.hpp"
#include "commands.hpp"
#include "csv_writer.hpp"
#include "errors.hpp"
#include "frame_export.hpp"
#include "phase/ode/integrate.hpp"

namespace phase::cli {

int runCommand(const SimulationSettings& settings, const std::string& outDir, std::ostream& out,
               const std::vector<std::string>& formats) {
  validate(settings);
  auto system = buildSystem(settings);
  FrameExport exports(formats, *system, outDir, settings.system);

  // Every input is checked before the first byte is written.
  const std::filesystem::path folder(outDir);
  prepareOutputFolder(folder);
  AtomicFile statesFile(folder / "states.csv");
  AtomicFile energyFile(folder / "energy.csv");
  CsvWriter states(statesFile);
  CsvWriter energy(energyFile);

  std::string header = "t";
  for (std::size_t i = 0; i < system->dimension(); ++i)
    header += fmt::format(",X{}", i);
  states.header(header);
  energy.header("t,kinetic,potential,total");

  IntegrateOptions options;
  options.method = settings.integrator;
  options.dt = settings.dt;
  options.outputTimes = frameTimes(settings.duration, settings.fps);
  Energy first{}, last{};
  std::size_t frames = 0;
  options.observer = [&](double t, std::span<const double> X) {
    const Energy e = system->energy(X);
    if (frames == 0) first = e;
    last = e;
    ++frames;
    states.row(t, X);
    exports.frame(t, X);
    const double values[] = {e.kinetic, e.potential, e.total()};
    energy.row(t, values);
  };

  const auto start = std::chrono::steady_clock::now();
  const IntegrateResult result = integrate(*system, 0.0, settings.duration, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!result.ok()) throw RunFailure(result.message);

  states.flush();
  energy.flush();
  statesFile.commit();
  energyFile.commit();
  exports.commit();

  fmt::print(out, "phase run: {} (dimension {}), {}, dt = {} s, duration {} s\n", settings.system,
             system->dimension(), settings.integrator, settings.dt, settings.duration);
  fmt::print(out, "  steps {}, f evaluations {}, frames {}, wall {:.3g} s ({:.3g}x real time)\n",
             result.stats.steps, result.stats.evaluations, frames, wall,
             wall > 0 ? settings.duration / wall : 0.0);
  fmt::print(out, "  energy {:.9g} J at the start, {:.9g} J at the end (change {:.3g} J)\n",
             first.total(), last.total(), last.total() - first.total());
  fmt::print(out, "  wrote {} and {}\n", statesFile.path().string(), energyFile.path().string());
  for (const auto& folder : exports.written())
    fmt::print(out, "  wrote {}{}\n", folder.string(), std::filesystem::path::preferred_separator);
  return 0;
}

}  // namespace phase::cli
