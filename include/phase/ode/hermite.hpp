#pragma once
/// \file
/// Cubic Hermite interpolation between two states with their derivatives: the dense output of
/// methods that have no continuous extension of their own. Third order accurate in between.

#include <span>

namespace phase {

/// Writes into out the cubic through (t0, x0) and (t1, x1) with slopes f0, f1, at time t.
void hermiteInterpolate(double t0, std::span<const double> x0, std::span<const double> f0,
                        double t1, std::span<const double> x1, std::span<const double> f1, double t,
                        std::span<double> out);

}  // namespace phase
