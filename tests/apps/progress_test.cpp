// The progress line: its wording and arithmetic on a fake clock, how often it reads the clock
// and redraws, the step-limit warning; and end to end, the line on a terminal (a pty from
// util-linux's `script`), nothing on a pipe, nothing with --quiet.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "phase/scene/builtin_scenes.hpp"
#include "phase_process.hpp"
#include "progress.hpp"

namespace {

using phase::cli::formatDuration;
using phase::cli::Progress;
using phase::cli::progressLine;
using phase::cli::ProgressOptions;

TEST(ProgressFormat, DurationsReadAsAPersonWouldSayThem) {
  EXPECT_EQ(formatDuration(0.42), "0.4 s");
  EXPECT_EQ(formatDuration(9.9), "9.9 s");
  EXPECT_EQ(formatDuration(12.4), "12 s");
  EXPECT_EQ(formatDuration(200), "3 min 20 s");
  EXPECT_EQ(formatDuration(2 * 3600 + 5 * 60 + 10), "2 h 05 min");
  EXPECT_EQ(formatDuration(3.25 * 86400), "3.2 days");
  EXPECT_EQ(formatDuration(950 * 365.25 * 86400), "950 years");
  EXPECT_EQ(formatDuration(-1), "0.0 s");
  EXPECT_EQ(formatDuration(1.0 / 0.0), "forever");
}

TEST(ProgressFormat, LineSaysTimePercentageSpeedAndTimeLeft) {
  // 2.5 of 10 simulated seconds in 0.5 s of wall time: 5x real time, 1.5 s to go.
  EXPECT_EQ(progressLine("", 2.5, 10, 0.5),
            "t = 2.5 s of 10 s  25.0%  5x real time  about 1.5 s left");
  EXPECT_EQ(progressLine("rk4 (3/22)", 1, 4, 8),
            "rk4 (3/22)  t = 1 s of 4 s  25.0%  0.125x real time  about 24 s left");
  // Before any simulated time has passed there is no speed to tell.
  EXPECT_EQ(progressLine("", 0, 10, 0.3), "t = 0 s of 10 s  0.0%");
  EXPECT_EQ(progressLine("", 1e-6, 1000, 2, 120),
            "t = 1e-06 s of 1000 s  0.0%  5e-07x real time  step limit in about 2 min 00 s");
}

/// A clock the test moves by hand, counting how often it is read.
struct FakeClock {
  double now = 100;
  int reads = 0;
  phase::cli::Clock clock() {
    return [this] {
      ++reads;
      return now;
    };
  }
};

/// The lines drawn so far: what follows each '\r' that is not all blanks.
std::vector<std::string> drawnLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream s(text);
  std::string piece;
  while (std::getline(s, piece, '\r')) {
    const auto end = piece.find_last_not_of(' ');
    if (end != std::string::npos) lines.push_back(piece.substr(0, end + 1));
  }
  return lines;
}

TEST(Progress, RedrawsAtMostTenTimesASecondAndClearsTheLine) {
  std::ostringstream err;
  FakeClock fake;
  {
    Progress progress({&err, true, false, 0}, fake.clock());
    progress.start("", 10);
    // 400 steps of 1/128 s wall and 1/64 s simulated each: 3.125 s of wall time.
    for (int k = 1; k <= 400; ++k) {
      fake.now += 1.0 / 128;
      progress.step(k / 64.0);
    }
  }
  const std::string text = err.str();
  const auto lines = drawnLines(text);
  // The first line at 0.25 s (step 32), then one every 13 steps (0.1 s is 12.8 of them): steps
  // 32, 45, ..., 396, 29 lines.
  EXPECT_EQ(lines.size(), 29u) << text;
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), "t = 0.5 s of 10 s  5.0%  2x real time  about 4.8 s left");
  EXPECT_EQ(lines.back(), "t = 6.188 s of 10 s  61.9%  2x real time  about 1.9 s left");
  // Cleared at the end: blanks over the line, the cursor back at its start, no newline.
  EXPECT_EQ(text.back(), '\r');
  EXPECT_EQ(text.find('\n'), std::string::npos);
}

TEST(Progress, ReadsTheClockFarLessOftenThanItSteps) {
  std::ostringstream err;
  FakeClock fake;
  Progress progress({&err, true, false, 0}, fake.clock());
  progress.start("", 1);
  fake.reads = 0;
  for (int k = 1; k <= 1'000'000; ++k) {
    fake.now += 1e-6;  // a step of a microsecond
    progress.step(k * 1e-6);
  }
  // A second of steps: about a hundred reads, not a million.
  EXPECT_LT(fake.reads, 1000);
  EXPECT_GT(fake.reads, 20);
}

TEST(Progress, NothingOffATerminalOrWhenQuiet) {
  for (const ProgressOptions& o :
       {ProgressOptions{nullptr, false, false, 0}, ProgressOptions{nullptr, true, true, 0}}) {
    std::ostringstream err;
    ProgressOptions options = o;
    options.err = &err;
    FakeClock fake;
    Progress progress(options, fake.clock());
    progress.start("", 10);
    for (int k = 1; k <= 200; ++k) {
      fake.now += 0.01;
      progress.step(k * 0.01);
    }
    progress.clear();
    EXPECT_EQ(err.str(), "");
  }
}

TEST(Progress, ALineWiderThanTheTerminalIsCut) {
  std::ostringstream err;
  FakeClock fake;
  Progress progress({&err, true, false, 30}, fake.clock());
  progress.start("a long label", 10);
  for (int k = 1; k <= 40; ++k) {
    fake.now += 0.01;
    progress.step(k * 0.01);
  }
  const auto lines = drawnLines(err.str());
  ASSERT_FALSE(lines.empty());
  for (const auto& line : lines)
    EXPECT_LE(line.size(), 29u) << line;
}

TEST(Progress, AStepCountBeyondTheLimitIsAnnouncedThenTimed) {
  std::ostringstream err;
  FakeClock fake;
  Progress progress({&err, false, false, 0}, fake.clock());  // piped: warnings only
  progress.start("", 1000, 1e15, 100'000'000);
  const std::string first =
      "phase: 1e+15 steps planned (duration / dt), more than the 1e+08 a run may take: it will "
      "stop at t = 0.0001 s with 'too many steps'\n";
  EXPECT_EQ(err.str(), first);
  // Steps of 2 microseconds: after a second, 500,000 of them.
  for (int k = 1; k <= 600'000; ++k) {
    fake.now += 2e-6;
    progress.step(k * 1e-12);
  }
  const std::string text = err.str();
  ASSERT_GT(text.size(), first.size());
  const std::string second = text.substr(first.size());
  EXPECT_NE(second.find("(2e-06 s a step): the 1e+08 steps of the limit take about 3 min 20 s; "
                        "all 1e+15 planned would take about 63.4 years\n"),
            std::string::npos)
      << second;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;
}

TEST(Progress, PlannedStepsAreDurationOverDtOnlyWhereTheStepIsFixed) {
  phase::Scene scene = phase::builtinScene("string", {});
  scene.settings.duration = 1000;
  scene.settings.dt = 1e-12;
  scene.settings.integrator = "rk4";
  EXPECT_DOUBLE_EQ(phase::cli::plannedSteps(scene), 1e15);
  scene.settings.integrator = "dopri5";  // picks its own steps on a scene where nothing acts
  EXPECT_EQ(phase::cli::plannedSteps(scene), 0);
}

class ProgressCli : public phase::testing::ScratchTest {
 protected:
  /// `phase ARGS` on a pseudo-terminal: what it showed there (stdout and stderr together).
  std::string onTerminal(const std::string& args) {
    const auto o = shell("script -qec '" + std::string(PHASE_CLI) + " " + args + "' /dev/null");
    EXPECT_EQ(o.code, 0) << o.out << o.err;
    return o.out;
  }
};

// Runs long enough for a few lines (a redraw every 0.1 s) and no longer: two million rk4 steps
// of the String take a second or more in Release; under the sanitizers (about 20 times slower)
// a tenth of that is as long. The same holds for `compare`, whose rosenbrock23 row is the
// slowest (about a second for 10 s of the String in Release).
#ifdef PHASE_SANITIZED
const std::string kLongDuration = "0.5";
const std::string kCompareDuration = "2";
#else
const std::string kLongDuration = "10";
const std::string kCompareDuration = "10";
#endif
const std::string kLongRun = "string --integrator rk4 --dt 5e-6 --duration " + kLongDuration + " ";

TEST_F(ProgressCli, RunShowsTheLineOnATerminalAndNothingOnAPipe) {
  const std::string shown = onTerminal("run " + kLongRun + "--out " + (dir_ / "a").string());
  const auto lines = drawnLines(shown);
  const auto progressLines = std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.find("s of " + kLongDuration + " s") != std::string::npos &&
           l.find("x real time") != std::string::npos && l.find(" left") != std::string::npos;
  });
  EXPECT_GE(progressLines, 2) << shown;
  EXPECT_NE(shown.find("phase run: built-in string"), std::string::npos) << shown;

  const auto piped = phase("run " + kLongRun + "--out " + (dir_ / "b").string());
  ASSERT_EQ(piped.code, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  EXPECT_EQ(piped.out.find('\r'), std::string::npos);
}

TEST_F(ProgressCli, QuietSilencesRunRenderAndCompare) {
  for (const std::string& args :
       {"run " + kLongRun + "--quiet --out " + (dir_ / "a").string(),
        "render " + kLongRun + "--fps 5 --width 32 --height 32 -q --out " +
            (dir_ / "frames").string(),
        "compare string --duration " + kCompareDuration + " --quiet"}) {
    const std::string shown = onTerminal(args);
    EXPECT_EQ(shown.find("x real time  about"), std::string::npos) << args << "\n" << shown;
    EXPECT_EQ(shown.find("% "), std::string::npos) << args << "\n" << shown;
  }
}

TEST_F(ProgressCli, RenderAndCompareShowTheLineOnATerminal) {
  const std::string render = onTerminal(
      "render " + kLongRun + "--fps 5 --width 32 --height 32 --out " + (dir_ / "frames").string());
  EXPECT_NE(render.find("\rsimulating  t = "), std::string::npos) << render;
  const std::string compare = onTerminal("compare string --duration " + kCompareDuration);
  EXPECT_NE(compare.find("\rrosenbrock23 ("), std::string::npos) << compare;
  // The line is cleared (blanks, back to its start) before the method's row is printed.
  EXPECT_NE(compare.find(" \rrosenbrock23      "), std::string::npos) << compare;
}

TEST_F(ProgressCli, ARunBeyondTheStepLimitSaysSoUpFront) {
  // Killed after 2 s: the warning and the estimate came long before the end.
  const auto o = shell("timeout -s KILL 2 " + std::string(PHASE_CLI) +
                       " run string --integrator rk4 --dt 1e-12 --duration 1000 --out " +
                       (dir_ / "a").string());
  EXPECT_NE(o.err.find("1e+15 steps planned (duration / dt), more than the 1e+08 a run may take"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("the 1e+08 steps of the limit take about"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("years"), std::string::npos) << o.err;
}

}  // namespace
