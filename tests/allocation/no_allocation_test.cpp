// After its first step at a given dimension, a stepper allocates nothing. Counted by replacing
// the global operator new for this test program.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "phase/phase.hpp"
#include "support/methods.hpp"

namespace {
std::atomic<long> allocations{0};
}

// None of the replacements is inlined: GCC would otherwise pair the malloc() and free() inside
// them with the operator new and delete of their callers and fail the build with
// -Wmismatched-new-delete (at -O1 under ASan, where gtest deletes a test object, and at -O2).
[[gnu::noinline]] void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept {
  std::free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
// The nothrow forms too (std::stable_sort's buffer, for one): left to the library, their
// memory would come from its operator new and go back through the free() above, which
// AddressSanitizer reports as a mismatch.
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace phase {
namespace {

long allocationsDuring(const std::function<void()>& work) {
  const long before = allocations.load();
  work();
  return allocations.load() - before;
}

TEST(NoAllocation, CounterSeesAnAllocation) {
  // The counter itself works: a vector allocates.
  EXPECT_GE(allocationsDuring([] {
              std::vector<double> v(10);
              (void)v;
            }),
            1);
}

TEST(NoAllocation, EveryStepperOnTheStringAfterTheFirstStep) {
  for (const auto& name : stepperNames()) {
    SCOPED_TRACE(name);
    auto system = makeString({.particles = 20});
    auto stepper = makeStepper(name);
    stepper->step(*system, 0.0, 1e-3);
    EXPECT_EQ(allocationsDuring([&] {
                for (int k = 1; k <= 50; ++k)
                  stepper->step(*system, k * 1e-3, 1e-3);
              }),
              0);
  }
}

TEST(NoAllocation, SharedAmongThreadsAfterTheFirstStep) {
  // Long enough that forces, springs, vector operations and CG products run in chunks on
  // several threads (threads.hpp): the chunking itself allocates nothing either. (The pool's
  // workers are made at the first shared loop, in the step outside the count.)
  const int saved = threads();
  setThreads(3);
  for (const char* name : {"rk4", "dopri5", "baraff_witkin"}) {
    SCOPED_TRACE(name);
    auto system = makeString({.particles = 20'000});
    auto stepper = makeStepper(name);
    stepper->step(*system, 0.0, 1e-4);
    EXPECT_EQ(allocationsDuring([&] {
                for (int k = 1; k <= 3; ++k)
                  stepper->step(*system, k * 1e-4, 1e-4);
              }),
              0);
  }
  setThreads(saved);
}

TEST(NoAllocation, CallableSystemAfterTheFirstStep) {
  auto system = makeOdeSystem(
      [](std::span<const double> y, double, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = -y[0];
      },
      {1.0, 0.0});
  for (const auto& info : stepperInfos()) {
    // Methods that need a second-order or mechanical system refuse a CallableSystem.
    if (!info.needs.empty()) continue;
    const std::string& name = info.name;
    SCOPED_TRACE(name);
    auto stepper = makeStepper(name);
    stepper->step(system, 0.0, 0.01);
    EXPECT_EQ(allocationsDuring([&] {
                for (int k = 1; k <= 50; ++k)
                  stepper->step(system, k * 0.01, 0.01);
              }),
              0);
  }
}

TEST(NoAllocation, ResizesOnceWhenTheDimensionChanges) {
  auto small = makeString({.particles = 5});
  auto large = makeString({.particles = 50});
  auto stepper = makeStepper("rk4");
  stepper->step(*small, 0.0, 1e-3);
  // A larger system once needs bigger work vectors; after that, none.
  EXPECT_GT(allocationsDuring([&] { stepper->step(*large, 0.0, 1e-3); }), 0);
  EXPECT_EQ(allocationsDuring([&] { stepper->step(*large, 1e-3, 1e-3); }), 0);
}

}  // namespace
}  // namespace phase

namespace phase {
namespace {

/// Every adaptive method of the registry (StepperInfo::adaptive): the embedded pairs and the
/// Rosenbrock methods.
std::vector<std::string> adaptiveMethods() {
  return test::stepperNamesWhere([](const StepperInfo& info) { return info.adaptive; });
}

class NoAllocationPerAdaptiveMethod : public testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Registry, NoAllocationPerAdaptiveMethod,
                         testing::ValuesIn(adaptiveMethods()), test::MethodName());

TEST_P(NoAllocationPerAdaptiveMethod, AdaptiveIntegrateAfterTheFirstStep) {
  // The observer at every step sees the run; the count starts after its first call at t > 0.
  const std::string& method = GetParam();
  auto system = makeString({.particles = 8});
  IntegrateOptions options;
  options.method = method;
  options.rtol = options.atol = 1e-7;
  for (int k = 0; k <= 40; ++k)
    options.outputTimes.push_back(k * 0.005);  // dense output inside the steps
  long atFirstStep = -1;
  options.observer = [&](double t, std::span<const double>) {
    if (t > 0 && atFirstStep < 0) atFirstStep = allocations.load();
  };
  const auto r = integrate(*system, 0.0, 0.2, options);
  ASSERT_TRUE(r.ok());
  ASSERT_GT(r.stats.steps, 5u);
  EXPECT_EQ(allocations.load() - atFirstStep, 0);
}

}  // namespace
}  // namespace phase

namespace phase {
namespace {

TEST(NoAllocation, ClothStrainLimit) {
  // A free cloth stretched to 1.5 times its width: the limiter corrects positions and
  // velocities and spins the angular momentum back, allocating nothing.
  ParticleSystem system;
  ClothOptions o;
  o.columns = 10;
  o.rows = 8;
  addCloth(system, o);
  const auto stretch = [&] {
    for (std::size_t i = 0; i < system.particleCount(); ++i) {
      const Vec3 x = system.particle(i).position;
      system.setPosition(i, Vec3(1.5 * x.x(), x.y(), 0.1 * x.x() * x.y()));
      system.setVelocity(i, Vec3(0.1, x.x(), -x.y()));
    }
  };
  stretch();
  system.limitStrain();
  stretch();
  StrainLimitStats stats;
  EXPECT_EQ(allocationsDuring([&] { stats = system.limitStrain(); }), 0);
  EXPECT_GT(stats.corrections, 0u);
}

}  // namespace
}  // namespace phase

// Appended: the Brusselator of tests/support (large sparse systems, issue 12).
#include "support/brusselator.hpp"

namespace phase {
namespace {

TEST(NoAllocation, BdfOnTheBrusselatorWithGmresAndWithSparseLU) {
  // Matrix-free GMRES (with the system's preconditioner and without) keeps its Krylov basis and
  // work vectors; sparse LU keeps its structure (Eigen's SparseLU numeric factorisation takes
  // its memory from malloc, which this counter does not see).
  const std::vector<MethodOptions> options = {
      MethodOptions{}.set("linear_solver", "gmres"),
      MethodOptions{}.set("linear_solver", "gmres").set("preconditioner", "none"),
      MethodOptions{}.set("linear_solver", "sparse_lu")};
  for (const auto& o : options) {
    test::Brusselator2D system(16);
    auto stepper = makeStepper("bdf", o);
    stepper->step(system, 0.0, 1e-3);
    EXPECT_EQ(allocationsDuring([&] {
                for (int k = 1; k <= 30; ++k)
                  stepper->step(system, k * 1e-3, 1e-3);
              }),
              0)
        << o.values.at("linear_solver");
  }
}

}  // namespace
}  // namespace phase
