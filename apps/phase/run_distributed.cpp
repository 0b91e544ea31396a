// `phase run` under mpirun: every rank loads the scene and runs its part of it
// (phase/mpi/distributed_scene.hpp); rank 0 gathers each frame by global particle id and
// writes the same states.csv and energy.csv as the one-rank run; --format vtk writes a piece
// per rank and frame, a .pvtp per frame and a .pvd (export_pvtp.hpp).
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "csv_writer.hpp"
#include "errors.hpp"
#include "export_pvtp.hpp"
#include "export_vtk.hpp"
#include "frame_data.hpp"
#include "frame_export.hpp"
#include "phase/mpi/distributed_scene.hpp"
#include "phase/ode/threads.hpp"
#include "run_summary.hpp"
#include "states_csv.hpp"

namespace phase::cli {
namespace fs = std::filesystem;

namespace {

/// The pieces of --format vtk, one per rank and frame: rank 0 writes them into a staging folder
/// and, after the run, moves it to DIR/vtk. It has the whole frame (gathered for states.csv)
/// and its mirror of the scene has the whole cloth, so each piece gets its rank's triangles and
/// lines, with the other ranks' particles they reach as ghost points (export_pvtp.hpp): no
/// exchange beyond the gather.
class PieceExport {
 public:
  PieceExport(const fs::path& folder, std::string name, int rank, int size, long stagingPid)
      : name_(std::move(name)),
        rank_(rank),
        size_(size),
        staging_(folder / fmt::format(".vtk.partial-{}", stagingPid)),
        target_(folder / "vtk") {
    if (rank_ == 0) {
      fs::remove_all(staging_);
      fs::create_directories(staging_);
    }
    MPI_Barrier(MPI_COMM_WORLD);  // the folder exists before any rank writes into it
  }
  ~PieceExport() {
    if (rank_ == 0 && !committed_) {
      std::error_code ignored;
      fs::remove_all(staging_, ignored);
    }
  }
  void frame(const mpi::DistributedFrame& f, const mpi::DistributedScene& run) {
    const std::size_t index = times_.size();
    times_.push_back(f.t);
    if (rank_ != 0) return;
    const PhysicalSystem& whole = *run.mirror()->system;
    if (whole.dimension() != f.global.size()) {
      throw std::logic_error("vtk pieces: the mirror of the scene lost count of particles");
    }
    const FrameData frame = frameData(whole, f.t, f.global);
    std::vector<std::string> pieces;
    PieceArrays arrays;
    for (int r = 0; r < size_; ++r) {
      pieces.push_back(piece(index, r));
      const FrameData part = framePiece(frame, f.owners, r, f.globalIds, arrays);
      writeTextFile(staging_ / pieces.back(), vtpText(part, &arrays));
    }
    const std::string file = fmt::format("{}_{:05d}.pvtp", name_, index);
    writeTextFile(staging_ / file, pvtpText(pieces, frame));
    files_.push_back(file);
  }
  /// Collective: every rank's pieces are written before rank 0 moves the folder.
  fs::path commit() {
    MPI_Barrier(MPI_COMM_WORLD);
    if (rank_ == 0) {
      writeTextFile(staging_ / (name_ + ".pvd"), pvdText(files_, times_));
      std::error_code error;
      fs::remove_all(target_, error);
      fs::rename(staging_, target_, error);
      if (error)
        throw RunFailure("cannot move frames into " + target_.string() + ": " + error.message());
      committed_ = true;
    }
    return target_;
  }

 private:
  std::string piece(std::size_t index, int rank) const {
    return fmt::format("{}_{:05d}_{}.vtp", name_, index, rank);
  }
  std::string name_;
  int rank_, size_;
  fs::path staging_, target_;
  std::vector<std::string> files_;
  std::vector<double> times_;
  bool committed_ = false;
};

}  // namespace

int runDistributedCommand(const SimulationSettings& settings, std::ostream& out,
                          const std::vector<std::string>& formats) {
  const mpi::Session session;
  const int rank = session.rank(), size = session.size();
  // Every rank reads the same input, so every rank fails alike on a bad one (and returns).
  Scene scene = loadSimulation(settings);
  const std::string outDir =
      !scene.settings.output.empty() ? scene.settings.output : std::string(kDefaultOutput);
  std::vector<std::string> allFormats = scene.settings.formats;
  allFormats.insert(allFormats.end(), formats.begin(), formats.end());
  bool vtk = false;
  for (const std::string& f : allFormats) {
    if (f == "vtk") {
      vtk = true;
    } else if (f != "csv") {
      throw UsageError("--format " + f + " is not written under mpirun (csv and vtk are)");
    }
  }
  try {
    mpi::DistributedScene::checkMethod(scene.settings);
  } catch (const std::invalid_argument& e) {  // alike on every rank: said once, by rank 0
    throw UsageError(rank == 0 ? e.what() : "");
  }
  std::unique_ptr<Scene> mirror;
  if (rank == 0) mirror = std::make_unique<Scene>(loadSimulation(settings));
  mpi::DistributedScene run(scene, std::move(mirror));

  const fs::path folder(outDir);
  long stagingPid = static_cast<long>(::getpid());
  MPI_Bcast(&stagingPid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
  std::unique_ptr<AtomicFile> rowsFile, energyFile;
  std::unique_ptr<CsvWriter> rows, energy;
  if (rank == 0) {
    prepareOutputFolder(folder);
    rowsFile = std::make_unique<AtomicFile>(folder / "states.rows");
    energyFile = std::make_unique<AtomicFile>(folder / "energy.csv");
    rows = std::make_unique<CsvWriter>(*rowsFile);
    energy = std::make_unique<CsvWriter>(*energyFile);
    energy->header("t,kinetic,potential,total");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  std::unique_ptr<PieceExport> pieces;
  if (vtk) {
    pieces =
        std::make_unique<PieceExport>(folder, exportName(settings.system), rank, size, stagingPid);
  }

  const std::size_t initialDimension = run.globalInitialDimension();
  std::size_t widest = initialDimension;
  bool varied = false;
  Energy first{}, last{};
  std::size_t frames = 0;
  const auto start = std::chrono::steady_clock::now();
  SceneRunResult result;
  try {
    result = run.run([&](const mpi::DistributedFrame& f) {
      ++frames;
      if (pieces) pieces->frame(f, run);
      if (rank != 0) return;
      const Energy e = run.mirror()->system->energy(f.global);
      if (frames == 1) first = e;
      last = e;
      widest = std::max(widest, f.global.size());
      varied = varied || f.global.size() != initialDimension;
      rows->row(f.t, f.global);
      const double values[] = {e.kinetic, e.potential, e.total()};
      energy->row(f.t, values);
    });
  } catch (const std::exception& e) {
    // A failure on one rank would leave the others waiting in a collective: end them all.
    std::cerr << "phase run (rank " << rank << " of " << size << "): " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Alike on every rank: rank 0 says it, the others only exit non-zero (cli.cpp prints nothing
  // for an empty message), so the user reads it once. Rank 0 says it here, before the session
  // ends: once a rank has exited non-zero, mpirun stops the others, and a reason printed after
  // MPI_Finalize (by cli.cpp) was lost in some runs (tests/mpi/check_distributed_run.py).
  if (!result.ok()) {
    if (rank == 0) std::cerr << "phase: error: " << result.message << std::endl;
    throw RunFailure(std::string());
  }
  fs::path vtkFolder;
  if (pieces) vtkFolder = pieces->commit();
  // Ghosts and messages per rank, for the summary.
  const unsigned long long mine[3] = {run.ghostCount(), run.ghostMessages(),
                                      run.ghostDoublesSent()};
  unsigned long long total[3] = {0, 0, 0};
  MPI_Reduce(mine, total, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank != 0) return 0;

  rows->flush();
  energy->flush();
  rowsFile->flush();
  AtomicFile statesFile(folder / "states.csv");
  assembleStates(statesFile, rowsFile->temporaryPath(), widest);
  statesFile.commit();
  energyFile->commit();

  const SceneSettings& s = scene.settings;
  const std::string stepping = isAdaptive(s.integrator) && !scene.actsBetweenSteps()
                                   ? fmt::format("adaptive, rtol = {}, atol = {}", s.rtol, s.atol)
                                   : fmt::format("dt = {} s", s.dt);
  const int threadCount = threads();
  fmt::print(
      out, "phase run: {} (dimension {}{}), {}, {}, duration {} s, {} rank{}, {} thread{} each\n",
      scene.source, initialDimension, varied ? fmt::format(", up to {}", widest) : "", s.integrator,
      stepping, s.duration, size, size == 1 ? "" : "s", threadCount, threadCount == 1 ? "" : "s");
  fmt::print(
      out,
      "  steps {} ({} rejected), f evaluations {} per rank, frames {}, wall {:.3g} s ({:.3g}x "
      "real time)\n",
      result.stats.steps, result.stats.rejected, result.stats.evaluations, frames, wall,
      wall > 0 ? s.duration / wall : 0.0);
  printSolverWork(out, result.stats);
  fmt::print(out,
             "  split by x into {} slabs: {} ghost particles, {} messages of {} doubles per f "
             "evaluation in all\n",
             size, total[0], total[1], total[2]);
  if (result.scene.contacts + result.scene.born + result.scene.expired > 0) {
    printContacts(
        out, result.scene,
        fmt::format(", particles born {}, expired {}, migrated between ranks {}, "
                    "slabs cut again {} times",
                    result.scene.born, result.scene.expired, run.migrated(), run.recuts()));
  }
  printStrainLimit(out, result.scene, result.stats.steps, " (on rank 0)");
  if (scene.particles != nullptr && !scene.particles->selfCollision().empty())
    printSelfCollision(out, result.scene, " (on rank 0)");
  fmt::print(out, "  energy {:.9g} J at the start, {:.9g} J at the end (change {:.3g} J)\n",
             first.total(), last.total(), last.total() - first.total());
  fmt::print(out, "  wrote {} and {}\n", (folder / "states.csv").string(),
             energyFile->path().string());
  if (!vtkFolder.empty())
    fmt::print(out, "  wrote {}{}\n", vtkFolder.string(), fs::path::preferred_separator);
  return 0;
}

}  // namespace phase::cli
