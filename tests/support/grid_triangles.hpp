#pragma once
// The triangles of an n x n grid of particles numbered row by row from `first`, two per cell,
// for the self-collision tests' sheets.
#include <array>
#include <cstdint>
#include <vector>

namespace phase::test {

inline void appendGridTriangles(std::vector<std::array<std::uint32_t, 3>>& triangles,
                                std::uint32_t first, std::uint32_t n) {
  for (std::uint32_t r = 0; r + 1 < n; ++r) {
    for (std::uint32_t c = 0; c + 1 < n; ++c) {
      const std::uint32_t i = first + r * n + c;
      triangles.push_back({i, i + 1, i + n});
      triangles.push_back({i + 1, i + n + 1, i + n});
    }
  }
}

}  // namespace phase::test
