// A ring of N nonlinear oscillators, q_i'' = k (q_{i-1} - 2 q_i + q_{i+1}) - q_i^3, split into
// contiguous blocks among the ranks: each rank holds its block of X and gets the q of its two
// neighbouring oscillators (the halo) from the neighbouring ranks at every evaluation of f.
// The same methods run on the whole ring on every rank (no reduction) give the reference:
// a fixed-step method gives it bit for bit (f is the same expression per component), an
// adaptive one to rounding (its error norm is summed per rank, then over the ranks).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "phase/mpi/communicator.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/stepper.hpp"

namespace {

constexpr double kCoupling = 4.0;

double ringQ(std::size_t i, std::size_t n) {
  const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
  return std::sin(a) + 0.3 * std::cos(3 * a);
}

/// Oscillators [begin, end) of a ring of n, state [q, v] per oscillator.
class RingSlice : public phase::OdeSystem, public phase::mpi::WorldReduction {
 public:
  RingSlice(std::size_t n, std::size_t begin, std::size_t end, bool split)
      : n_(n), begin_(begin), count_(end - begin), split_(split), x_(2 * count_) {
    for (std::size_t k = 0; k < count_; ++k)
      x_[2 * k] = ringQ(begin_ + k, n_);
  }
  std::size_t dimension() const override { return x_.size(); }
  void getState(std::span<double> X) const override { std::copy(x_.begin(), x_.end(), X.begin()); }
  void setState(std::span<const double> X) override { std::copy(X.begin(), X.end(), x_.begin()); }
  void evaluateDerivatives(std::span<const double> X, double,
                           std::span<double> dXdt) const override {
    double left = 0, right = 0;  // q of the oscillators before and after the block
    if (!split_) {
      left = X[2 * (count_ - 1)];
      right = X[0];
    } else {
      // The halo: my first q goes to the rank before, my last to the rank after.
      const int rank = phase::mpi::worldRank(), size = phase::mpi::worldSize();
      const int before = (rank + size - 1) % size, after = (rank + 1) % size;
      MPI_Request requests[4];
      const double first = X[0], last = X[2 * (count_ - 1)];
      MPI_Irecv(&left, 1, MPI_DOUBLE, before, 1, MPI_COMM_WORLD, &requests[0]);
      MPI_Irecv(&right, 1, MPI_DOUBLE, after, 0, MPI_COMM_WORLD, &requests[1]);
      MPI_Isend(&first, 1, MPI_DOUBLE, before, 0, MPI_COMM_WORLD, &requests[2]);
      MPI_Isend(&last, 1, MPI_DOUBLE, after, 1, MPI_COMM_WORLD, &requests[3]);
      MPI_Waitall(4, requests, MPI_STATUSES_IGNORE);
    }
    for (std::size_t k = 0; k < count_; ++k) {
      const double q = X[2 * k];
      const double qm = k == 0 ? left : X[2 * (k - 1)];
      const double qp = k + 1 == count_ ? right : X[2 * (k + 1)];
      dXdt[2 * k] = X[2 * k + 1];
      dXdt[2 * k + 1] = kCoupling * (qm - 2 * q + qp) - q * q * q;
    }
  }

 private:
  std::size_t n_, begin_, count_;
  bool split_;
  std::vector<double> x_;
};

/// The whole ring alone: an OdeSystem without a Reduction.
class WholeRing final : public phase::OdeSystem {
 public:
  explicit WholeRing(std::size_t n) : slice_(n, 0, n, false) {}
  std::size_t dimension() const override { return slice_.dimension(); }
  void getState(std::span<double> X) const override { slice_.getState(X); }
  void setState(std::span<const double> X) override { slice_.setState(X); }
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override {
    slice_.evaluateDerivatives(X, t, dXdt);
  }

 private:
  RingSlice slice_;
};

struct Outcome {
  std::vector<double> state;
  phase::IntegrateResult result;
};

Outcome run(phase::OdeSystem& system, const std::string& method, bool adaptive) {
  phase::IntegrateOptions o;
  o.method = method;
  o.adaptive = adaptive;
  o.dt = adaptive ? 0.0 : 1e-2;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  Outcome out;
  out.result = phase::integrate(system, 0.0, 2.0, o);
  out.state.resize(system.dimension());
  system.getState(out.state);
  return out;
}

/// Rank r's block of n oscillators: uneven on purpose (rank 0 has 5 more than its share).
std::pair<std::size_t, std::size_t> block(std::size_t n) {
  const auto rank = static_cast<std::size_t>(phase::mpi::worldRank());
  const auto size = static_cast<std::size_t>(phase::mpi::worldSize());
  const auto edge = [&](std::size_t r) {
    return r == 0 ? 0 : r == size ? n : std::min(n, r * (n / size) + 5);
  };
  return {edge(rank), edge(rank + 1)};
}

void compareWithWholeRing(const std::string& method, bool adaptive, double tolerance) {
  constexpr std::size_t kN = 64;
  ASSERT_GE(phase::mpi::worldSize(), 2) << "run under mpirun -np 2 (or more)";
  const auto [begin, end] = block(kN);
  RingSlice split(kN, begin, end, true);
  WholeRing whole(kN);
  const Outcome mine = run(split, method, adaptive);
  const Outcome reference = run(whole, method, adaptive);
  ASSERT_TRUE(mine.result.ok()) << mine.result.message;
  ASSERT_TRUE(reference.result.ok()) << reference.result.message;
  // The same decisions on every rank as in the one-rank run: the same steps and rejections.
  EXPECT_EQ(mine.result.stats.steps, reference.result.stats.steps);
  EXPECT_EQ(mine.result.stats.rejected, reference.result.stats.rejected);
  if (adaptive) {
    EXPECT_GT(mine.result.stats.steps, 10u);  // enough steps for the norms to matter
  }
  double worst = 0;
  for (std::size_t k = 0; k < mine.state.size(); ++k)
    worst = std::max(worst, std::abs(mine.state[k] - reference.state[2 * begin + k]));
  EXPECT_LE(worst, tolerance) << method << " on rank " << phase::mpi::worldRank();
}

TEST(SplitOde, Rk4IsBitIdenticalToTheOneRankRun) {
  compareWithWholeRing("rk4", false, 0.0);
}

TEST(SplitOde, Dopri5MatchesTheOneRankRun) {
  compareWithWholeRing("dopri5", true, 1e-12);
}

TEST(SplitOde, Dop853MatchesTheOneRankRun) {
  compareWithWholeRing("dop853", true, 1e-12);
}

TEST(SplitOde, ReductionsAreGlobalInsideAScopeOnly) {
  const int size = phase::mpi::worldSize();
  const phase::mpi::WorldReduction world;
  EXPECT_EQ(phase::globalSum(1.0), 1.0);  // no scope: this process alone
  const phase::ReductionScope scope(&world);
  EXPECT_EQ(phase::globalSum(1.0), static_cast<double>(size));
  EXPECT_EQ(phase::globalCount(3), 3.0 * size);
  EXPECT_EQ(phase::globalMax(static_cast<double>(phase::mpi::worldRank())), size - 1.0);
  EXPECT_FALSE(phase::globalAll(phase::mpi::worldRank() != 0));
  EXPECT_TRUE(phase::globalAll(true));
}

}  // namespace

int main(int argc, char** argv) {
  const phase::mpi::Session session;
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 prints the report; every rank runs every test (they are collective).
  if (session.rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int failed = RUN_ALL_TESTS();
  int anyFailed = failed;
  MPI_Allreduce(&failed, &anyFailed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return anyFailed;
}
