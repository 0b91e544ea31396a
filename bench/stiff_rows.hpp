#pragma once
// One measured run of a stiff work–precision bench (phase or its peer CVODE), and the data
// file that phase_bench_stiff and phase_bench_brusselator write and phase_stiff_verdict reads:
// one row per line, whitespace-separated, '#' comments, blank lines between blocks (gnuplot's
// `index`). Names carry no spaces.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace phase::bench {

struct StiffRow {
  std::string problem;  ///< e.g. robertson, brusselator32
  std::string column;   ///< analytic (the Jacobian given to both codes) or neither
  std::string solver;   ///< cvode, or the phase method (rodas4, bdf_gmres, ...)
  double rtol = 0;
  long steps = 0, rejected = 0, f = 0, jacobians = 0, factorizations = 0;
  double wall = 0;   ///< seconds, the fastest of the runs
  double error = 0;  ///< worst relative error of any component at the end
  bool ok = true;
};

inline constexpr const char* kStiffRowHeader =
    "# problem column solver rtol steps rejected f jacobians factorizations wall_s error ok";

inline void writeRow(std::FILE* out, const StiffRow& r) {
  std::fprintf(out, "%s %s %s %.1e %ld %ld %ld %ld %ld %.6e %.6e %d\n", r.problem.c_str(),
               r.column.c_str(), r.solver.c_str(), r.rtol, r.steps, r.rejected, r.f, r.jacobians,
               r.factorizations, r.wall, r.error, r.ok ? 1 : 0);
}

/// Every row of a data file; throws std::runtime_error naming the file and line when one is
/// malformed.
inline std::vector<StiffRow> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be opened");
  std::vector<StiffRow> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    StiffRow r;
    int ok = 0;
    if (!(s >> r.problem >> r.column >> r.solver >> r.rtol >> r.steps >> r.rejected >> r.f >>
          r.jacobians >> r.factorizations >> r.wall >> r.error >> ok)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 12 fields (" +
                               kStiffRowHeader + ")");
    }
    r.ok = ok != 0;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace phase::bench
