// The two numbers of the scaling model (docs/scaling.md) that belong to the network, measured
// between two ranks: the latency of a message (half a round trip of a small message) and the
// bandwidth of a large one, and the time of one MPI_Allreduce of a double (what every step's
// error norm and every CG dot product costs across ranks).
//
//   mpirun -np 2 build/release/bench/phase_bench_mpi_pingpong
//
// Prints one line per message size, then the model's inputs as `alpha_s`, `beta_bytes_per_s`
// and `allreduce_s`, which scripts/scaling_model.py reads.
// The C API only: Open MPI's deprecated C++ bindings do not compile warning-free.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace {

// Seconds per one-way message of `bytes`: the best of several batches of round trips (the
// best, not the mean, because this shared machine's other work only ever adds time).
double oneWaySeconds(int rank, int bytes, int roundTrips) {
  std::vector<char> buffer(static_cast<std::size_t>(std::max(bytes, 1)));
  const int other = 1 - rank;
  double best = 1e30;
  for (int batch = 0; batch < 5; ++batch) {
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    for (int k = 0; k < roundTrips; ++k) {
      if (rank == 0) {
        MPI_Send(buffer.data(), bytes, MPI_CHAR, other, 0, MPI_COMM_WORLD);
        MPI_Recv(buffer.data(), bytes, MPI_CHAR, other, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      } else {
        MPI_Recv(buffer.data(), bytes, MPI_CHAR, other, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(buffer.data(), bytes, MPI_CHAR, other, 0, MPI_COMM_WORLD);
      }
    }
    const double elapsed = (MPI_Wtime() - start) / (2.0 * roundTrips);
    best = std::min(best, elapsed);
  }
  // Both ranks report the same number: rank 0's.
  MPI_Bcast(&best, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return best;
}

double allreduceSeconds(int repetitions) {
  double best = 1e30;
  for (int batch = 0; batch < 5; ++batch) {
    double value = 1.0, sum = 0.0;
    MPI_Barrier(MPI_COMM_WORLD);
    const double start = MPI_Wtime();
    for (int k = 0; k < repetitions; ++k)
      MPI_Allreduce(&value, &sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    best = std::min(best, (MPI_Wtime() - start) / repetitions);
  }
  MPI_Bcast(&best, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "phase_bench_mpi_pingpong: run it on 2 ranks\n");
    MPI_Finalize();
    return 2;
  }
  if (rank == 0) std::printf("| bytes | one-way us | MB/s |\n|---:|---:|---:|\n");
  double alpha = 0, beta = 0;
  for (int bytes : {8, 64, 512, 4096, 32768, 262144, 2097152, 16777216}) {
    const int trips = bytes <= 4096 ? 2000 : (bytes <= 262144 ? 200 : 20);
    const double t = oneWaySeconds(rank, bytes, trips);
    if (bytes == 8) alpha = t;
    if (bytes == 16777216) beta = bytes / (t - alpha);
    if (rank == 0) std::printf("| %d | %.2f | %.0f |\n", bytes, t * 1e6, bytes / t / 1e6);
  }
  const double reduce = allreduceSeconds(5000);
  if (rank == 0) {
    std::printf("alpha_s %.4g\nbeta_bytes_per_s %.4g\nallreduce_s %.4g\n", alpha, beta, reduce);
  }
  MPI_Finalize();
  return 0;
}
