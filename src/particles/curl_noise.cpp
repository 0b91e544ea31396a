#include "phase/particles/curl_noise.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace phase {

CurlNoise::CurlNoise(double speed, double scale, int modes, double period, unsigned seed) {
  if (!(speed >= 0) || !(scale > 0) || modes < 1 || !(period > 0)) {
    throw std::invalid_argument("curl noise: speed must be >= 0, scale and period > 0, modes >= 1");
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uniform(0, 2 * std::numbers::pi);
  const double wavenumber = 2 * std::numbers::pi / scale;
  for (int m = 0; m < modes; ++m) {
    Vec3 direction(gauss(rng), gauss(rng), gauss(rng));
    Vec3 amplitude(gauss(rng), gauss(rng), gauss(rng));
    direction.normalize();
    const Vec3 k = wavenumber * direction;
    Vec3 curl = k.cross(amplitude);
    if (curl.norm() > 0) curl *= speed / (curl.norm() * std::sqrt(static_cast<double>(modes)));
    modes_.push_back(
        {k, curl, 2 * std::numbers::pi / period * (0.5 + uniform(rng) / 6.3), uniform(rng)});
  }
}

Vec3 CurlNoise::velocity(const Vec3& x, double t) const {
  Vec3 u = Vec3::Zero();
  for (const Mode& m : modes_)
    u += std::cos(m.k.dot(x) + m.omega * t + m.phase) * m.curlA;
  return u;
}

Eigen::Matrix3d CurlNoise::gradient(const Vec3& x, double t) const {
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  for (const Mode& m : modes_)
    g -= std::sin(m.k.dot(x) + m.omega * t + m.phase) * m.curlA * m.k.transpose();
  return g;
}

}  // namespace phase
