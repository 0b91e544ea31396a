#include "phase/particles/systems/cloth.hpp"

#include <cmath>
#include <stdexcept>

#include "phase/particles/forces/springs.hpp"

namespace phase {
namespace {

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("cloth: " + what);
}

}  // namespace

std::vector<std::size_t> clothPinSet(const ClothOptions& o) {
  const int last = o.columns - 1, bottom = o.rows - 1;
  std::vector<std::size_t> set;
  if (o.pin == "none") return set;
  if (o.pin == "top-edge") {
    for (int c = 0; c < o.columns; ++c)
      set.push_back(clothIndex(o, 0, c));
  } else if (o.pin == "top-corners") {
    set = {clothIndex(o, 0, 0), clothIndex(o, 0, last)};
  } else if (o.pin == "corners") {
    set = {clothIndex(o, 0, 0), clothIndex(o, 0, last), clothIndex(o, bottom, 0),
           clothIndex(o, bottom, last)};
  } else if (o.pin == "left-edge") {
    for (int r = 0; r < o.rows; ++r)
      set.push_back(clothIndex(o, r, 0));
  } else {
    throw std::invalid_argument("cloth: unknown pin set '" + o.pin +
                                "'; valid: none, top-edge, top-corners, corners, left-edge");
  }
  return set;
}

std::size_t addCloth(ParticleSystem& system, const ClothOptions& o) {
  check(o.columns >= 2 && o.rows >= 2, "columns and rows must be at least 2");
  check(o.width > 0 && o.height > 0 && std::isfinite(o.width) && std::isfinite(o.height),
        "width and height must be positive");
  check(o.mass > 0 && std::isfinite(o.mass), "mass must be positive");
  check(o.maxStretch > 0 && std::isfinite(o.maxStretch), "max_stretch must be positive");
  check(o.orientation == "vertical" || o.orientation == "horizontal",
        "orientation must be \"vertical\" or \"horizontal\", got \"" + o.orientation + "\"");
  const std::string name = !o.name.empty() ? o.name
                           : system.surfaces().empty()
                               ? std::string("cloth")
                               : "cloth_" + std::to_string(system.surfaces().size() + 1);
  system.checkSurfaceName(name);
  const std::size_t count = static_cast<std::size_t>(o.rows * o.columns);
  std::vector<bool> pinned(count, false);
  for (std::size_t i : clothPinSet(o))
    pinned[i] = true;
  for (std::size_t i : o.pinnedIndices) {
    check(i < count, "pinned index " + std::to_string(i) + " is past the last particle (" +
                         std::to_string(count) + " particles)");
    pinned[i] = true;
  }

  const double dx = o.width / (o.columns - 1);
  const double dy = o.height / (o.rows - 1);
  const Vec3 across(1, 0, 0);
  const Vec3 down = o.orientation == "vertical" ? Vec3(0, -1, 0) : Vec3(0, 0, 1);
  const std::size_t first = system.particleCount();
  for (int r = 0; r < o.rows; ++r) {
    for (int c = 0; c < o.columns; ++c) {
      Particle p;
      p.position = o.origin + (c * dx) * across + (r * dy) * down;
      p.mass = o.mass;
      p.pinned = pinned[clothIndex(o, r, c)];
      system.addParticle(p);
    }
  }

  std::vector<std::uint32_t> members(count);
  for (std::size_t k = 0; k < count; ++k)
    members[k] = static_cast<std::uint32_t>(first + k);
  StrainLimiter& limiter = system.strainLimiter();
  limiter.beginGroup(std::move(members));
  auto springs = std::make_unique<Springs>();
  auto link = [&](int r0, int c0, int r1, int c1, const SpringFamily& family, bool limited) {
    if (r1 < 0 || r1 >= o.rows || c1 < 0 || c1 >= o.columns) return;
    const auto i = static_cast<std::uint32_t>(first + clothIndex(o, r0, c0));
    const auto j = static_cast<std::uint32_t>(first + clothIndex(o, r1, c1));
    const double rest = std::hypot((c1 - c0) * dx, (r1 - r0) * dy);
    springs->add({i, j, family.stiffness, family.damping, rest});
    if (limited) limiter.addLink(i, j, rest, o.maxStretch);
  };
  for (int r = 0; r < o.rows; ++r) {
    for (int c = 0; c < o.columns; ++c) {
      link(r, c, r, c + 1, o.structural, true);
      link(r, c, r + 1, c, o.structural, true);
      link(r, c, r + 1, c + 1, o.shear, true);
      link(r, c, r + 1, c - 1, o.shear, true);
      link(r, c, r, c + 2, o.flex, false);
      link(r, c, r + 2, c, o.flex, false);
    }
  }
  system.addForce(std::move(springs));

  Surface surface;
  surface.name = name;
  surface.firstTriangle = system.triangles().size();
  for (int r = 0; r < o.rows; ++r) {
    for (int c = 0; c < o.columns; ++c) {
      surface.particles.push_back(static_cast<std::uint32_t>(first + clothIndex(o, r, c)));
      surface.uv.push_back(
          {static_cast<double>(c) / (o.columns - 1), static_cast<double>(r) / (o.rows - 1)});
    }
  }
  // Two triangles per grid cell, wound counter-clockwise seen from +z (vertical) / +y.
  for (int r = 0; r + 1 < o.rows; ++r) {
    for (int c = 0; c + 1 < o.columns; ++c) {
      const auto a = static_cast<std::uint32_t>(first + clothIndex(o, r, c));
      const auto b = static_cast<std::uint32_t>(first + clothIndex(o, r, c + 1));
      const auto d = static_cast<std::uint32_t>(first + clothIndex(o, r + 1, c));
      const auto e = static_cast<std::uint32_t>(first + clothIndex(o, r + 1, c + 1));
      system.addTriangle({a, d, e});
      system.addTriangle({a, e, b});
    }
  }
  surface.triangleCount = system.triangles().size() - surface.firstTriangle;
  system.addSurface(std::move(surface));
  return first;
}

}  // namespace phase
