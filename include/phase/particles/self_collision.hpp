#pragma once
/// \file
/// Cloth self-collision after a step (Bridson, Fedkiw & Anderson, "Robust treatment of
/// collisions, contact and friction for cloth animation", SIGGRAPH 2002), for any integrator:
/// given every mesh particle's position x0 at the step's start (kept from the end of the last
/// call) and the step's result x1, v1, it works on the average velocities vbar = (x1 - x0) / h:
///
/// 1. proximity: every point–triangle and edge–edge pair closer than the thickness at x0 whose
///    relative normal velocity is below 0.1 (thickness - distance) / h gets an impulse that
///    raises it to that (an inelastic stop plus a gentle push apart), in the same traversal
///    as the first pass of 2 (each pair repulsed before its motion is checked);
/// 2. continuous collision detection of the motion x0 + t h vbar (ccd.hpp): each pair that
///    becomes coplanar while touching gets an inelastic impulse that leaves it separating at
///    0.1 thickness / h, Gauss–Seidel over the pairs, pass after pass until a pass finds none;
/// 3. rigid impact zones when that has not converged after a few passes: the particles of
///    colliding pairs are merged into zones, and each zone moves with the rigid velocity field
///    that keeps its linear and angular momentum (v = V + w x (x0 - c); a zone with a pinned
///    particle does not move); zones grow until a pass finds no collision between zones. The
///    motion within a zone is an invertible affine map of x0, so it creates no crossing there,
///    and every pass that finds one merges zones: it ends, at worst with one zone.
///
/// Then x1 = x0 + h vbar and v1 changes by what vbar did. Impulses act along a pair's normal
/// with the weights of ccd.hpp and m^-1 (zero for a pinned particle), so a free mesh keeps its
/// linear momentum. The broad phase is a bounding-volume hierarchy built once per mesh over its
/// triangles and one over its edges. Walking them costs most of a pass (some 80 nodes per
/// vertex and per edge of a cloth), so a walk keeps what it finds as a list of candidate pairs,
/// found with every box grown by a margin (a Verlet list, as molecular dynamics keeps its
/// neighbours), and later passes test only those pairs while every box, less the mesh's mean
/// motion since, stays within its grown box: a cloth falling or lying still walks the trees
/// once. The pairs a pass tests, and their order, are those a walk of its own boxes would give.
/// Boxes sweep each primitive's motion less the mean motion of the whole mesh, which leaves
/// every pair's relative motion as it is. Nothing is allocated per call once the list has grown
/// to its largest.
///
/// Every surface added is checked against itself and against the other surfaces added; a pair
/// uses the larger of its particles' thicknesses.

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/particles/ccd.hpp"
#include "phase/particles/particle_state.hpp"

namespace phase {

/// What one or more apply() calls did.
struct SelfCollisionStats {
  std::uint64_t proximityImpulses = 0;  ///< repulsions at the step's start
  std::uint64_t collisionImpulses = 0;  ///< impulses for collisions along the step
  std::uint64_t collisionPasses = 0;    ///< passes of continuous detection, the last included
  std::uint64_t impactZoneSteps = 0;    ///< steps that needed rigid impact zones
  std::uint64_t largestImpactZone = 0;  ///< particles, the largest zone of any step
  /// Passes that walked the hierarchies to find the candidate pairs again (the others reused
  /// the last pairs found: the mesh had moved too little since)
  std::uint64_t broadPhaseWalks = 0;
  /// Wall time (s) of the proximity and continuous passes and of the impact zones (the broad
  /// phase included), for measurements.
  double collisionSeconds = 0, zoneSeconds = 0;
  SelfCollisionStats& operator+=(const SelfCollisionStats& o) {
    collisionSeconds += o.collisionSeconds;
    zoneSeconds += o.zoneSeconds;
    proximityImpulses += o.proximityImpulses;
    collisionImpulses += o.collisionImpulses;
    collisionPasses += o.collisionPasses;
    impactZoneSteps += o.impactZoneSteps;
    largestImpactZone = std::max(largestImpactZone, o.largestImpactZone);
    broadPhaseWalks += o.broadPhaseWalks;
    return *this;
  }
};

class SelfCollision {
 public:
  /// Adds the triangles (particle indices of `state`, 6 doubles a particle) of one surface with
  /// its thickness (m, > 0 and finite); their particles' positions in `state` become the start
  /// of the next step. Throws std::invalid_argument for a bad thickness or an index past the
  /// state.
  void addSurface(std::span<const std::array<std::uint32_t, 3>> triangles, double thickness,
                  std::span<const double> state);

  bool empty() const { return triangles_.empty(); }

  /// Continuous passes before impact zones take over (>= 1); 8 unless set.
  void setMaxPasses(int passes);

  /// The next step starts from `state` (after the state was replaced by hand); the next pass
  /// walks the hierarchies (the candidate pairs kept were found for other positions).
  void restart(std::span<const double> state);

  /// Resolves the step of length h (s, > 0) that ended in `state` (changed in place). `mass`,
  /// `inverseMass`, `pinned` as for the StrainLimiter. The positions it leaves become the next
  /// step's start.
  SelfCollisionStats apply(std::span<double> state, std::span<const double> mass,
                           std::span<const double> inverseMass,
                           std::span<const std::uint8_t> pinned, double h);

  /// Resolves a correction made to the state after apply() (by the strain limiter, say): the
  /// motion from where the last call left the particles to `state`, taken as lasting h, by the
  /// continuous passes and impact zones of apply() but without its proximity repulsion (that
  /// acted on the step already; repeated per correction it would push twice). A correction
  /// that makes no pair collide leaves `state` as it is, up to rounding.
  SelfCollisionStats applyCorrection(std::span<double> state, std::span<const double> mass,
                                     std::span<const double> inverseMass,
                                     std::span<const std::uint8_t> pinned, double h);

  /// Renumbers after particles were removed (Force::particlesRemoved's map); the triangles and
  /// edges with a removed particle are dropped and the hierarchies rebuilt.
  void particlesRemoved(std::span<const std::size_t> newIndex);

 private:
  struct Box {
    Vec3 lo, hi;
  };
  struct Node {
    Box box;
    std::int32_t left = -1, right = -1;  // children; a leaf has left < 0
    // A leaf's primitive; an inner node's largest primitive index below it (query's `after`).
    std::int32_t item = -1;
  };
  struct Tree {
    std::vector<Node> nodes;  // parents before children (refit runs backwards)
    void build(std::span<const Box> boxes);
    void refit(std::span<const Box> boxes);
    // Calls visit(k) for every primitive k > after whose box overlaps `box`, in depth-first
    // order (subtrees holding no such k are skipped: an edge's query needs only the edges after
    // it, and a cloth's edges, sorted by particle, are numbered much as they lie).
    template <class Visit>
    void query(const Box& box, Visit&& visit, std::int64_t after = -1) const;
  };
  // A collision found in a detection pass: kind, the four local vertices, what was found.
  struct Found {
    PairKind kind;
    std::array<std::uint32_t, 4> v;
    Impact impact;
  };

  void rebuild();
  // apply() and applyCorrection(): with or without the proximity repulsion.
  SelfCollisionStats resolve(std::span<double> state, std::span<const double> mass,
                             std::span<const double> inverseMass,
                             std::span<const std::uint8_t> pinned, double h, bool proximity);
  // Per vertex, triangle and edge: the box of x0 (swept false) or of the motion
  // x0 -> x0 + h vbar, padded by `padding` times the vertices' thickness.
  void sweptBoxes(bool swept, double padding);
  enum class Pass { proximityAndRespond, respond, gather };
  // Finds the colliding pairs of the motion x0 + t h vbar and returns how many; responds to
  // each when found with an impulse (Gauss–Seidel), or gathers them in found_ (skipping pairs
  // inside one impact zone). The first pass also repulses pairs within the thickness at x0
  // (counted in proximityImpulses) before checking their motion.
  std::size_t detect(double h, Pass pass, std::uint64_t& proximityImpulses);
  // Calls pair(kind, vertices) for each candidate pair whose boxes overlap now, from the list
  // of candidates (made again first where the boxes have left their grown boxes).
  template <class Pair>
  void forEachCandidate(Pair&& pair);
  // The mean of the vertex boxes' centres.
  Vec3 meanVertexCentre() const;
  // Whether every vertex box, less the mean motion since the list was made, lies within its
  // grown box (with a margin for rounding).
  bool candidatesHold() const;
  // Refits the trees to the boxes given and calls pointTriangle(vertex, triangle) and
  // edgeEdge(edge, edge) for each pair of primitives that share no vertex and whose boxes
  // overlap, in the trees' depth-first order.
  template <class PointTriangle, class EdgeEdge>
  void walk(std::span<const Box> vertex, std::span<const Box> triangle, std::span<const Box> edge,
            PointTriangle&& pointTriangle, EdgeEdge&& edgeEdge);
  // Walks the trees with every box grown by skin_ and keeps the pairs found.
  void findCandidates();
  // The triangle and edge boxes as the unions of their vertices' boxes.
  void unionBoxes(std::span<const Box> vertex, std::span<Box> triangle, std::span<Box> edge) const;
  // Raises the pair's relative normal velocity to targetSpeed; false when it was not below.
  bool impulse(const std::array<std::uint32_t, 4>& v, const Proximity& near, double targetSpeed);
  bool impactZones(double h, SelfCollisionStats& stats);
  std::uint32_t zoneOf(std::uint32_t v);
  void rigidify(std::span<const std::uint32_t> members);

  // The mesh, in local vertex numbers.
  std::vector<std::uint32_t> particle_;  // local vertex -> particle
  std::vector<double> thickness_;        // per local vertex
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::array<std::uint32_t, 2>> edges_;
  std::vector<Vec3> start_;  // x0 per local vertex
  int maxPasses_ = 8;
  double h_ = 1;  // the step of the call in progress

  // Per call (sized once).
  std::vector<Vec3> vbar_;
  std::vector<double> invMass_;  // 0 for a pinned particle
  std::vector<double> vmass_;
  std::vector<std::uint8_t> vpinned_;
  std::vector<Box> vertexBox_, triangleBox_, edgeBox_;
  Tree triangleTree_, edgeTree_;
  // The candidate pairs, (vertex, triangle) and (edge, edge), in the order of a walk, and the
  // grown boxes they were found with.
  std::vector<std::array<std::uint32_t, 2>> pointTriangleCandidates_, edgeEdgeCandidates_;
  std::vector<Box> grownVertexBox_, grownTriangleBox_, grownEdgeBox_;
  Vec3 grownCentre_ = Vec3::Zero();  // the mean centre of the vertex boxes then
  double skin_ = 0;                  // how far the boxes were grown on every side
  bool haveCandidates_ = false;
  double largestSweep_ = 0;  // of any vertex in the last boxes, less the mean motion (m)
  std::uint64_t walks_ = 0;  // broadPhaseWalks of the call in progress
  std::vector<Found> found_;
  std::vector<std::uint32_t> zone_;  // union–find parent
  std::vector<std::uint8_t> zoneTouched_;
  std::vector<std::uint32_t> zoneMembers_;
};

}  // namespace phase
