#pragma once
/// \file
/// MPI_COMM_WORLD for phase: whether this process was started by mpirun, the MPI session
/// (MPI_Init .. MPI_Finalize), and the solver side's Reduction (phase/ode/reduction.hpp) over
/// all ranks. mpi.h stays inside phase::mpi's sources.

#include <span>

#include "phase/ode/reduction.hpp"

namespace phase::mpi {

/// True when the environment says that a launcher (Open MPI's mpirun: OMPI_COMM_WORLD_SIZE;
/// MPICH, Slurm: PMI_SIZE) started this process. Reads the environment only: a plain run
/// never touches MPI.
bool launchedByMpirun();

/// MPI_Init on construction (once per process), MPI_Finalize on destruction.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

/// Sums, maxima and logical ands over every rank of MPI_COMM_WORLD (MPI_Allreduce).
class WorldReduction : public Reduction {
 public:
  void sumOverProcesses(std::span<double> values) const override;
  double maxOverProcesses(double value) const override;
  bool allProcesses(bool value) const override;
};

/// The rank of this process in MPI_COMM_WORLD, and how many there are.
int worldRank();
int worldSize();

}  // namespace phase::mpi
