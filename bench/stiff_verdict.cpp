// Issue 12's benchmark goal, judged from measured rows (bench/stiff_rows.hpp) rather than by
// eye. For every problem, column and CVODE row (one CVODE tolerance): the cheapest wall time at
// which some phase method reaches CVODE's achieved error, against CVODE's wall. Two readings:
//   measured: the fastest phase run whose error is at most CVODE's;
//   interpolated: along each method's work–precision curve (consecutive rtols, log wall
//     linear in log error between two runs that bracket CVODE's error), the least over methods
//     (never above the measured reading).
// Goal: interpolated ratio <= 0.5 on the small problems, <= 1 on the Brusselator. And `auto`
// (where measured) within 2 times the best phase method other than auto's variants (such as
// auto_rodas5p) at each such error.
//
// Then issue 12's item-1 bar, from the same rows: with differences (column neither) every phase
// method takes at most 1.3 times the steps it takes with the analytic Jacobian and reaches an
// error within 3 times (of the analytic run's, or of 0.01 rtol where that is smaller: the form
// of tests/ode/stiff_runs.hpp).
//
// Usage: phase_stiff_verdict DATA_FILE...   (prints markdown; exit 0 even when a goal is missed)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "stiff_rows.hpp"

namespace {

using phase::bench::StiffRow;
constexpr double kNever = std::numeric_limits<double>::infinity();

/// The wall at which `curve` (one method's ok rows) reaches `error`: measured and interpolated.
std::pair<double, double> costAt(std::vector<StiffRow> curve, double error) {
  std::sort(curve.begin(), curve.end(),
            [](const StiffRow& a, const StiffRow& b) { return a.rtol > b.rtol; });
  double measured = kNever;
  for (const auto& r : curve)
    if (r.error <= error) measured = std::min(measured, r.wall);
  double interpolated = measured;
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    const StiffRow &a = curve[i], &b = curve[i + 1];
    const double lo = std::min(a.error, b.error), hi = std::max(a.error, b.error);
    if (!(error >= lo && error <= hi) || lo <= 0 || a.wall <= 0 || b.wall <= 0) continue;
    const double s = a.error == b.error ? 0.0
                                        : (std::log(error) - std::log(a.error)) /
                                              (std::log(b.error) - std::log(a.error));
    interpolated = std::min(interpolated,
                            std::exp(std::log(a.wall) + s * (std::log(b.wall) - std::log(a.wall))));
  }
  return {measured, interpolated};
}

std::string ratio(double x) {
  if (!std::isfinite(x)) return "not reached";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  return buffer;
}

void itemOneBar(const std::vector<StiffRow>& rows) {
  struct Worst {
    double steps = 0, error = 0;
    int runs = 0, met = 0;
  };
  std::map<std::string, Worst> worst;
  std::vector<std::string> methods;
  std::printf(
      "\n| method | problem | rtol | steps (neither / analytic) | error (neither / "
      "max(analytic, 0.01 rtol)) |\n|---|---|---|---|---|\n");
  for (const auto& d : rows) {
    if (d.column != "neither" || d.solver.rfind("cvode", 0) == 0 ||
        d.problem.rfind("brusselator", 0) == 0)
      continue;
    for (const auto& a : rows) {
      if (a.column != "analytic" || a.problem != d.problem || a.solver != d.solver ||
          a.rtol != d.rtol)
        continue;
      const double steps = static_cast<double>(d.steps) / static_cast<double>(a.steps);
      const double error = d.error / std::max(a.error, 0.01 * d.rtol);
      if (!worst.count(d.solver)) methods.push_back(d.solver);
      Worst& w = worst[d.solver];
      ++w.runs;
      const bool met = d.ok && a.ok && steps <= 1.3 && error < 3;
      w.met += met ? 1 : 0;
      if (!met)
        std::printf("| %s | %s | %.0e | %.2f | %.2f |\n", d.solver.c_str(), d.problem.c_str(),
                    d.rtol, steps, error);
      w.steps = std::max(w.steps, steps);
      w.error = std::max(w.error, error);
    }
  }
  std::printf(
      "\n| method | runs meeting the bar | worst steps ratio | worst error ratio |\n"
      "|---|---|---|---|\n");
  for (const auto& m : methods) {
    const Worst& w = worst[m];
    std::printf("| %s | %d of %d | %.2f | %.2f |\n", m.c_str(), w.met, w.runs, w.steps, w.error);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: phase_stiff_verdict DATA_FILE...\n");
    return 2;
  }
  std::vector<StiffRow> rows;
  try {
    for (int i = 1; i < argc; ++i) {
      const auto more = phase::bench::readRows(argv[i]);
      rows.insert(rows.end(), more.begin(), more.end());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "phase_stiff_verdict: %s\n", e.what());
    return 1;
  }
  // problem, column -> method -> rows
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::vector<StiffRow>>>
      groups;
  std::vector<std::pair<std::string, std::string>> order;
  std::set<std::pair<std::string, std::string>> seen;
  std::vector<StiffRow> failedPeers;
  for (const auto& r : rows) {
    const auto key = std::make_pair(r.problem, r.column);
    if (seen.insert(key).second) order.push_back(key);
    if (r.ok) groups[key][r.solver].push_back(r);
    if (!r.ok && r.solver.rfind("cvode", 0) == 0) failedPeers.push_back(r);
  }
  std::printf(
      "| problem | column | CVODE row | CVODE error | CVODE wall ms | best phase (interp.) | "
      "phase / CVODE measured | interpolated | goal | auto / best |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  struct Summary {
    double worst = 0, worstAuto = 0;
    int targets = 0, met = 0, autoMet = 0, autoTargets = 0;
    std::map<std::string, double> worstVariant;  // auto_* / best, worst over the targets
  };
  std::map<std::pair<std::string, std::string>, Summary> summaries;
  for (const auto& key : order) {
    const auto& methods = groups[key];
    const bool large = key.first.rfind("brusselator", 0) == 0;
    const double goal = large ? 1.0 : 0.5;
    Summary& sum = summaries[key];
    for (const auto& [peer, peerRows] : methods) {
      if (peer.rfind("cvode", 0) != 0) continue;
      for (const auto& c : peerRows) {
        double bestMeasured = kNever, bestInterpolated = kNever, bestNonAuto = kNever,
               autoCost = kNever;
        std::string bestName = "-";
        for (const auto& [method, curve] : methods) {
          if (method.rfind("cvode", 0) == 0) continue;
          const auto [m, i] = costAt(curve, c.error);
          bestMeasured = std::min(bestMeasured, m);
          if (i < bestInterpolated) {
            bestInterpolated = i;
            bestName = method;
          }
          if (method == "auto") {
            autoCost = i;
          } else if (method.rfind("auto", 0) != 0) {  // auto's variants are not "the best"
            bestNonAuto = std::min(bestNonAuto, i);
          }
        }
        for (const auto& [method, curve] : methods) {
          if (method.rfind("auto_", 0) != 0 || !std::isfinite(bestNonAuto)) continue;
          double& w = sum.worstVariant[method];
          w = std::max(w, costAt(curve, c.error).second / bestNonAuto);
        }
        const double r = bestInterpolated / c.wall;
        const bool met = r <= goal;
        ++sum.targets;
        sum.met += met ? 1 : 0;
        sum.worst = std::max(sum.worst, r);
        std::string autoText = "-";
        if (methods.count("auto") && std::isfinite(bestNonAuto)) {
          const double a = autoCost / bestNonAuto;
          ++sum.autoTargets;
          sum.autoMet += a <= 2 ? 1 : 0;
          sum.worstAuto = std::max(sum.worstAuto, a);
          autoText = ratio(a);
        }
        std::printf("| %s | %s | %s %.0e | %.2e | %.3f | %s | %s | %s | %s | %s |\n",
                    key.first.c_str(), key.second.c_str(), peer.c_str(), c.rtol, c.error,
                    1e3 * c.wall, bestName.c_str(), ratio(bestMeasured / c.wall).c_str(),
                    ratio(r).c_str(), met ? "met" : "NOT met", autoText.c_str());
      }
    }
  }
  for (const auto& r : failedPeers)
    std::printf("| %s | %s | %s %.0e | failed (error %.2e) | %.3f | - | - | - | no target | - |\n",
                r.problem.c_str(), r.column.c_str(), r.solver.c_str(), r.rtol, r.error,
                1e3 * r.wall);
  std::printf(
      "\n| problem | column | goal (phase / CVODE wall) | met | worst ratio | auto within 2x "
      "best | worst auto / best |\n|---|---|---|---|---|---|---|\n");
  for (const auto& key : order) {
    const Summary& s = summaries[key];
    if (s.targets == 0) {
      std::printf("| %s | %s | no CVODE peer | - | - | - | - |\n", key.first.c_str(),
                  key.second.c_str());
      continue;
    }
    const bool large = key.first.rfind("brusselator", 0) == 0;
    std::printf("| %s | %s | <= %s | %d of %d | %s | %s | %s |\n", key.first.c_str(),
                key.second.c_str(), large ? "1" : "0.5", s.met, s.targets, ratio(s.worst).c_str(),
                s.autoTargets
                    ? (std::to_string(s.autoMet) + " of " + std::to_string(s.autoTargets)).c_str()
                    : "-",
                s.autoTargets ? ratio(s.worstAuto).c_str() : "-");
  }
  std::printf("\n| problem | column | auto variant | worst variant / best |\n|---|---|---|---|\n");
  for (const auto& key : order) {
    for (const auto& [variant, w] : summaries[key].worstVariant)
      std::printf("| %s | %s | %s | %s |\n", key.first.c_str(), key.second.c_str(), variant.c_str(),
                  ratio(w).c_str());
  }
  itemOneBar(rows);
  return 0;
}
