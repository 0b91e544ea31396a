// The String demo stepped with rk4 by phase and by Boost.Odeint's runge_kutta4, with the same
// system and the same force code, in one binary. Reported as ns per particle-step.
//
// The particle system offers its state in place (StateView), so phase's rk4 advances it where
// it lies, as Odeint steps its std::vector; without the view it would pay getState and
// setState, two copies of the state per step. Both evaluate f through
// ParticleSystem::evaluateDerivatives, so the difference is the stepper's own work.
//
// The second argument is the thread count (phase::setThreads), which f's loops use in both;
// phase's vector operations use it too, Odeint's (range_algebra) run on one thread.
#include <benchmark/benchmark.h>

#include <boost/numeric/odeint.hpp>
#include <vector>

#include "phase/phase.hpp"

namespace {

constexpr double kStep = 1e-4;

std::unique_ptr<phase::ParticleSystem> makeBenchString(std::int64_t particles) {
  phase::StringOptions options;
  options.particles = static_cast<int>(particles);
  return phase::makeString(options);
}

void reportPerParticleStep(benchmark::State& state, std::int64_t particles) {
  state.counters["per_particle_step"] =
      benchmark::Counter(static_cast<double>(state.iterations() * particles),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// Sets the thread count of the benchmark's second argument for its run.
class BenchThreads {
 public:
  explicit BenchThreads(const benchmark::State& state) : saved_(phase::threads()) {
    phase::setThreads(static_cast<int>(state.range(1)));
  }
  ~BenchThreads() { phase::setThreads(saved_); }
  BenchThreads(const BenchThreads&) = delete;
  BenchThreads& operator=(const BenchThreads&) = delete;

 private:
  int saved_;
};

void BM_phase_rk4(benchmark::State& state) {
  const auto particles = state.range(0);
  const BenchThreads threads(state);
  auto system = makeBenchString(particles);
  auto stepper = phase::makeStepper("rk4");
  stepper->step(*system, 0.0, kStep);  // sizes the work vectors, outside the timing
  double t = kStep;
  for (auto _ : state) {
    stepper->step(*system, t, kStep);
    t += kStep;
  }
  benchmark::DoNotOptimize(system->state().data());
  reportPerParticleStep(state, particles);
}

void BM_odeint_rk4(benchmark::State& state) {
  const auto particles = state.range(0);
  const BenchThreads threads(state);
  auto system = makeBenchString(particles);
  std::vector<double> x(system->dimension());
  system->getState(x);
  auto f = [&system](const std::vector<double>& X, std::vector<double>& dXdt, double t) {
    system->evaluateDerivatives(X, t, dXdt);
  };
  boost::numeric::odeint::runge_kutta4<std::vector<double>> stepper;
  stepper.do_step(f, x, 0.0, kStep);  // sizes the work vectors, outside the timing
  double t = kStep;
  for (auto _ : state) {
    stepper.do_step(f, x, t, kStep);
    t += kStep;
  }
  benchmark::DoNotOptimize(x.data());
  reportPerParticleStep(state, particles);
}

// The physical floor of one step: four evaluations of f and nothing else.
void BM_four_evaluations(benchmark::State& state) {
  const auto particles = state.range(0);
  const BenchThreads threads(state);
  auto system = makeBenchString(particles);
  std::vector<double> x(system->dimension()), dxdt(system->dimension());
  system->getState(x);
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i)
      system->evaluateDerivatives(x, 0.0, dxdt);
    benchmark::DoNotOptimize(dxdt.data());
  }
  reportPerParticleStep(state, particles);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"particles", "threads"});
  for (std::int64_t particles : {1'000, 100'000, 1'000'000}) {
    for (std::int64_t threads : {1, 2})
      b->Args({particles, threads});
  }
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_phase_rk4)->Apply(sizes);
BENCHMARK(BM_odeint_rk4)->Apply(sizes);
BENCHMARK(BM_four_evaluations)->Apply(sizes);

}  // namespace

BENCHMARK_MAIN();
