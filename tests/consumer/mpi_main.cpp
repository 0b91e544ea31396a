// An outside program that links the installed phase::mpi: every rank adds rank + 1 through
// phase's WorldReduction (MPI_Allreduce), and the sum must be size (size + 1) / 2.
#include <cstdio>
#include <phase/mpi/communicator.hpp>

int main() {
  const phase::mpi::Session session;
  double value[1] = {static_cast<double>(session.rank() + 1)};
  phase::mpi::WorldReduction().sumOverProcesses(value);
  const double expected = session.size() * (session.size() + 1) / 2.0;
  if (session.rank() == 0)
    std::printf("phase::mpi: %d ranks, sum %g (expected %g)\n", session.size(), value[0], expected);
  return value[0] == expected ? 0 : 1;
}
