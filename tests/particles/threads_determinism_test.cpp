// Every thread count gives the same bits (threads.hpp): a cloth large enough that its springs,
// per-particle forces, vector operations and the Baraff–Witkin CG products are all shared
// among threads, stepped with 1, 2 and 3 threads and compared with ==.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "phase/ode/method_options.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/threads.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/turbulence.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "support/thread_count.hpp"

namespace phase {
namespace {

using test::ThreadCount;

// 76 x 76: 5776 particles, about 23000 springs and 17328 degrees of freedom: several chunks
// of the particle loops, the springs, the CG products and (just) the vector operations.
std::unique_ptr<ParticleSystem> makeCloth() {
  auto system = std::make_unique<ParticleSystem>();
  ClothOptions options;
  options.columns = options.rows = 76;
  options.pin = "top-corners";
  addCloth(*system, options);
  system->addForce(std::make_unique<Gravity>());
  system->addForce(std::make_unique<ViscousDrag>(0.01));
  system->addForce(std::make_unique<Turbulence>(CurlNoise(0.5, 0.3), 0.02));
  return system;
}

std::vector<double> run(int threadCount, const char* method, double h, int steps,
                        const MethodOptions& options = {}) {
  const ThreadCount count(threadCount);
  auto system = makeCloth();
  auto stepper = makeStepper(method, options);
  for (int k = 0; k < steps; ++k)
    stepper->step(*system, k * h, h);
  const auto state = system->state();
  return {state.begin(), state.end()};
}

TEST(ThreadDeterminism, DerivativesAreTheSameOnEveryThreadCount) {
  auto system = makeCloth();
  std::vector<double> x(system->state().begin(), system->state().end());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] += 1e-3 * static_cast<double>(i % 7);  // stretch the springs unevenly
  std::vector<std::vector<double>> f;
  for (int n : {1, 2, 3}) {
    const ThreadCount count(n);
    f.emplace_back(x.size());
    system->evaluateDerivatives(x, 0.1, f.back());
  }
  EXPECT_EQ(f[0], f[1]);
  EXPECT_EQ(f[0], f[2]);
  // Gravity alone accelerates a free particle at rest by g: the forces did act.
  EXPECT_NE(f[0][3 * 6 + 4], 0.0);
}

TEST(ThreadDeterminism, Rk4StatesAreTheSameOnEveryThreadCount) {
  const auto one = run(1, "rk4", 1e-4, 3);
  EXPECT_EQ(run(2, "rk4", 1e-4, 3), one);
  EXPECT_EQ(run(3, "rk4", 1e-4, 3), one);
  EXPECT_NE(one, run(1, "rk4", 1e-4, 0));  // it moved
}

TEST(ThreadDeterminism, BaraffWitkinStatesAreTheSameOnEveryThreadCount) {
  // The default preconditioner (Gauss–Seidel sweeps), and one whose CG multiplies by A.
  for (const char* preconditioner : {"symmetric_gauss_seidel", "block_diagonal"}) {
    // Thirty CG iterations are plenty to tell one rounding from another, and keep it quick.
    const auto options =
        MethodOptions().set("preconditioner", preconditioner).set("cg_iterations", "30");
    const auto one = run(1, "baraff_witkin", 1.0 / 60, 1, options);
    EXPECT_EQ(run(2, "baraff_witkin", 1.0 / 60, 1, options), one) << preconditioner;
    if (preconditioner[0] == 'b') {  // the sweeps are serial: 3 threads only where CG shares
      EXPECT_EQ(run(3, "baraff_witkin", 1.0 / 60, 1, options), one) << preconditioner;
    }
  }
}

}  // namespace
}  // namespace phase
