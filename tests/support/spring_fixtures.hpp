#pragma once
// Springs and states for the tests of threaded springs: an uneven state (every spring
// stretched or squeezed and moving, so that sums round differently in different orders), and
// the springs of a cloth listed kind by kind, as the cloth builder lists them (horizontal
// structural, vertical structural, shear, then bend), so that a particle's springs lie far
// apart in the list.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "phase/particles/forces/springs.hpp"

namespace phase::test {

/// Positions and velocities of n particles, jittered from a seeded generator.
inline std::vector<double> unevenState(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<double> x(kParticleStride * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      x[kParticleStride * i + c] = static_cast<double>((i * (c + 3)) % 101) * 0.01 + jitter(random);
      x[kParticleStride * i + 3 + c] = jitter(random);
    }
  }
  return x;
}

/// A spring i-j of stiffness k, damping 0.1 k and rest length 0.07 m.
inline void addSpring(Springs& springs, std::size_t i, std::size_t j, double k) {
  springs.add({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), k, 0.1 * k, 0.07});
}

/// Removes every tenth particle (i % 10 == 3) of n from the springs' view (the springs on it
/// are dropped, the others renumbered); returns how many particles are left.
inline std::size_t removeEveryTenthParticle(Springs& springs, std::size_t n) {
  std::vector<std::size_t> newIndex(n);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i)
    newIndex[i] = i % 10 == 3 ? Force::kRemoved : kept++;
  springs.particlesRemoved(newIndex);
  return kept;
}

/// The n - 1 springs of a chain (stiffness 50) in shuffled order, every third one naming its
/// upper end first.
inline void addShuffledChain(Springs& springs, std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n - 1);
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
  for (std::size_t k : order) {
    if (k % 3 == 0) {
      addSpring(springs, k + 1, k, 50);
    } else {
      addSpring(springs, k, k + 1, 50);
    }
  }
}

/// Calls add(i, j, stiffness) for every spring, particle (r, c) being r * columns + c. With
/// `upperEndFirst` the vertical springs name their upper end (the larger index) first.
template <class Add>
void addClothSpringsByKind(int columns, int rows, Add add, bool upperEndFirst = false) {
  const auto at = [&](int r, int c) { return static_cast<std::size_t>(r * columns + c); };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c + 1 < columns; ++c)
      add(at(r, c), at(r, c + 1), 400.0);
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      if (upperEndFirst) {
        add(at(r + 1, c), at(r, c), 400.0);
      } else {
        add(at(r, c), at(r + 1, c), 400.0);
      }
    }
  }
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < columns; ++c) {
      add(at(r, c), at(r + 1, c + 1), 100.0);
      add(at(r, c + 1), at(r + 1, c), 100.0);
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c + 2 < columns; ++c)
      add(at(r, c), at(r, c + 2), 20.0);
}

}  // namespace phase::test
