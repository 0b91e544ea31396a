#pragma once
/// \file
/// Strain limiting for cloth (Provot, "Deformation constraints in a mass-spring model to
/// describe rigid cloth behavior", Graphics Interface 1995): after a step, every limited link
/// (a cloth's structural and shear springs) longer than (1 + max_stretch) times its rest length
/// is shortened to that length by moving its two ends towards each other, in Gauss–Seidel
/// sweeps over the links until none is longer than the limit by more than a tolerance. Then
/// the ends of every link that was shortened lose the part of their relative velocity that
/// still stretches it (an inelastic impulse: energy only leaves).
///
/// Every correction is mass-weighted (a pinned particle has infinite mass and is never moved),
/// so the centre of mass and the linear momentum of a free cloth are kept exactly. Shortening
/// a link whose ends move sideways relative to each other changes the angular momentum
/// (sum m x × v with x changed and v not); for a group with no pinned particle that change is
/// tracked and given back as a rigid spin about the group's centre of mass, so the limiter
/// keeps its angular momentum too. A pinned group exchanges momentum with its pins anyway.
///
/// It acts on a particle state [x1, v1, x2, v2, ...] and allocates nothing per call.

#include <cstdint>
#include <span>
#include <vector>

#include "phase/particles/particle_state.hpp"

namespace phase {

/// What one or more apply() calls did.
struct StrainLimitStats {
  std::uint64_t corrections = 0;  ///< link shortenings (one link may be shortened per sweep)
  std::uint64_t sweeps = 0;       ///< Gauss–Seidel sweeps over the links, checks included
  std::uint64_t unconverged = 0;  ///< calls that stopped at the sweep limit above tolerance
  StrainLimitStats& operator+=(const StrainLimitStats& o) {
    corrections += o.corrections;
    sweeps += o.sweeps;
    unconverged += o.unconverged;
    return *this;
  }
};

class StrainLimiter {
 public:
  /// A link between particles i and j that may not be longer than maxLength (m).
  struct Link {
    std::uint32_t i = 0;
    std::uint32_t j = 0;
    double restLength = 0;  ///< m
    double maxLength = 0;   ///< m, (1 + max_stretch) restLength
  };

  /// Starts a new group (one cloth) made of `particles`; the links added next belong to it.
  /// Throws std::invalid_argument for an empty list.
  void beginGroup(std::vector<std::uint32_t> particles);
  /// Adds a link of the current group that may stretch at most by maxStretch (> 0, finite)
  /// over restLength (> 0). Throws std::invalid_argument for bad values, i == j, no group
  /// begun, or an end that is not one of the group's particles.
  void addLink(std::uint32_t i, std::uint32_t j, double restLength, double maxStretch);

  bool empty() const { return links_.empty(); }
  const std::vector<Link>& links() const { return links_; }

  /// Sweeps at most this many times per call (>= 1); 300 unless set. With 100, a 256 x 256
  /// cloth draping over a ball (scenes/cloth-large.toml) ended steps 1.3 % of rest past its
  /// limit; with 300, 0.1 %. A call that converges stops sooner, so only those steps pay.
  void setMaxSweeps(int sweeps);
  /// Successive over-relaxation of the position sweeps: a link past its limit is shortened by
  /// this many times its excess, never below its rest length; in [1, 2), 1 being Provot's plain
  /// projection. 1.8 unless set: on the flag under baraff_witkin at h = 1/60 s plain sweeps
  /// needed some 60 per step and often stopped at the sweep limit, 1.8 some 10.
  void setOverRelaxation(double factor);
  /// Converged when no link is longer than its limit by more than this fraction of its rest
  /// length (> 0); 1e-3 unless set.
  void setTolerance(double relative);

  /// Whether `state` (6 doubles per particle) already meets apply()'s convergence test: no link
  /// longer than its limit by more than the tolerance. Corrects nothing.
  bool withinLimit(std::span<const double> state) const;

  /// Corrects `state` (6 doubles per particle) in place. `mass` and `inverseMass` are m and 1/m
  /// per particle, `pinned` non-zero for particles that never move (they count as infinite
  /// mass).
  StrainLimitStats apply(std::span<double> state, std::span<const double> mass,
                         std::span<const double> inverseMass, std::span<const std::uint8_t> pinned);

  /// Drops links with a removed end and renumbers the rest (Force::particlesRemoved's map).
  void particlesRemoved(std::span<const std::size_t> newIndex);

 private:
  struct Group {
    std::size_t firstLink = 0;
    std::size_t linkCount = 0;
    std::vector<std::uint32_t> particles;
  };
  /// Restores the group's angular momentum after it changed by deltaL: a rigid spin about its
  /// centre of mass, which changes neither its centre of mass nor its linear momentum.
  static void spinBack(const Group& group, const Vec3& deltaL, std::span<double> state,
                       std::span<const double> mass);

  std::vector<Link> links_;
  std::vector<Group> groups_;
  std::vector<std::uint8_t> corrected_;  // per link, during apply()
  std::vector<Vec3> angularChange_;      // per group, during apply()
  int maxSweeps_ = 300;
  double tolerance_ = 1e-3;
  double overRelaxation_ = 1.8;
};

}  // namespace phase
