// A run killed with SIGKILL leaves its temporary files; the next run into that folder removes
// them, and only them: a live process's files and the user's own stay.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "atomic_file.hpp"
#include "phase_process.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

class Leftovers : public phase::testing::ScratchTest {
 protected:
  /// Starts `argv` as a child of this test, its output discarded; returns its pid.
  pid_t start(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args)
      argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    return pid;
  }
  static void killAndReap(pid_t pid) {
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
  static void touch(const fs::path& p) { std::ofstream(p) << "x"; }
};

TEST_F(Leftovers, TheNextRunRemovesWhatAKilledRunLeftAndNothingElse) {
  const fs::path out = dir_ / "out";
  // 10^8 steps of rk4: minutes, killed long before its end.
  const pid_t run = start({PHASE_CLI, "run", "string", "--integrator", "rk4", "--dt", "1e-6",
                           "--duration", "100", "--format", "npz,vtk", "--out", out.string()});
  const std::string id = std::to_string(run);
  const fs::path rows = out / ("states.rows.tmp-" + id), energy = out / ("energy.csv.tmp-" + id),
                 npz = out / ("frames.npz.states.tmp-" + id), vtk = out / (".vtk.partial-" + id);
  for (int i = 0; i < 100 && !fs::exists(vtk); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-way through its frames
  killAndReap(run);
  ASSERT_TRUE(fs::exists(rows));
  ASSERT_TRUE(fs::exists(energy));
  ASSERT_TRUE(fs::exists(npz));
  ASSERT_TRUE(fs::is_directory(vtk));
  EXPECT_FALSE(fs::exists(out / "states.csv"));  // nothing half-written under a final name

  // A process that is still alive, with files of phase's names, and files of the user's own.
  const pid_t live = start({"/bin/sleep", "30"});
  const std::string liveId = std::to_string(live);
  touch(out / ("energy.csv.tmp-" + liveId));
  fs::create_directories(out / (".obj.partial-" + liveId));
  for (const char* mine :
       {"energy.csv.tmp-old", "notes.tmp-1", "states.csv.tmp-12x", "vtk.partial-1"})
    touch(out / mine);

  const auto again = phase("run string --duration 0.2 --out " + out.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_FALSE(fs::exists(rows));
  EXPECT_FALSE(fs::exists(energy));
  EXPECT_FALSE(fs::exists(npz));
  EXPECT_FALSE(fs::exists(vtk));
  EXPECT_TRUE(fs::exists(out / ("energy.csv.tmp-" + liveId)));
  EXPECT_TRUE(fs::is_directory(out / (".obj.partial-" + liveId)));
  for (const char* mine :
       {"energy.csv.tmp-old", "notes.tmp-1", "states.csv.tmp-12x", "vtk.partial-1"})
    EXPECT_TRUE(fs::exists(out / mine)) << mine;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
  killAndReap(live);
}

TEST_F(Leftovers, ARenderRemovesWhatAKilledRenderLeftBesideItsTarget) {
  const pid_t gone = start({"/bin/true"});
  killAndReap(gone);  // reaped: its pid names no process now (unless reused at once)
  const std::string id = std::to_string(gone);
  touch(dir_ / (".clip.partial-" + id + ".mp4"));
  touch(dir_ / (".clip.partial-" + id + ".mp4.log"));
  fs::create_directories(dir_ / (".frames.partial-" + id));
  touch(dir_ / "clip.mp4.partial-1");  // not a name phase writes
  EXPECT_EQ(phase::cli::removeLeftovers(dir_), 3u);
  EXPECT_FALSE(fs::exists(dir_ / (".clip.partial-" + id + ".mp4")));
  EXPECT_FALSE(fs::exists(dir_ / (".frames.partial-" + id)));
  EXPECT_TRUE(fs::exists(dir_ / "clip.mp4.partial-1"));
}

TEST(ProcessMayExist, OnlyAProcessKnownGoneIsGone) {
  EXPECT_TRUE(phase::cli::processMayExist(::getpid()));
  EXPECT_TRUE(phase::cli::processMayExist(1));  // init: alive, perhaps not ours to signal
  EXPECT_FALSE(phase::cli::processMayExist(0));
  EXPECT_FALSE(phase::cli::processMayExist(-5));
}

}  // namespace
