#include "phase/ode/hermite.hpp"

namespace phase {

void hermiteInterpolate(double t0, std::span<const double> x0, std::span<const double> f0,
                        double t1, std::span<const double> x1, std::span<const double> f1, double t,
                        std::span<double> out) {
  const double h = t1 - t0;
  const double s = (t - t0) / h;
  const double s2 = s * s;
  const double s3 = s2 * s;
  // The four cubic Hermite basis polynomials on [0, 1].
  const double h00 = 2 * s3 - 3 * s2 + 1;
  const double h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2;
  const double h11 = s3 - s2;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
  }
}

}  // namespace phase
