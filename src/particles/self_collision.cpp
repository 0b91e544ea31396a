#include "phase/particles/self_collision.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "phase/ode/number_format.hpp"

namespace phase {

namespace {

// CCD calls a pair in contact at a root of its coplanarity cubic when it is this fraction of
// its thickness apart or closer (a margin for the rounding of the root and the distance).
constexpr double kContactTolerance = 1e-3;
// The separating speed a response leaves, in thickness per step (Bridson et al.'s 0.1).
constexpr double kSeparation = 0.1;
// Rounds of impact-zone growth before the whole mesh becomes one zone.
constexpr std::size_t kZoneRounds = 64;
// The candidate list's boxes are grown by this many thicknesses on every side.
constexpr double kSkin = 0.5;

bool overlap(const Vec3& alo, const Vec3& ahi, const Vec3& blo, const Vec3& bhi) {
  return alo.x() <= bhi.x() && blo.x() <= ahi.x() && alo.y() <= bhi.y() && blo.y() <= ahi.y() &&
         alo.z() <= bhi.z() && blo.z() <= ahi.z();
}

}  // namespace

// ---- The bounding-volume hierarchy ----

void SelfCollision::Tree::build(std::span<const Box> boxes) {
  nodes.clear();
  if (boxes.empty()) return;
  nodes.reserve(2 * boxes.size());
  std::vector<std::int32_t> items(boxes.size());
  std::iota(items.begin(), items.end(), 0);
  std::vector<Vec3> centre(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k)
    centre[k] = 0.5 * (boxes[k].lo + boxes[k].hi);
  // Median split along the longest axis of the centres, parents before children.
  const auto split = [&](auto&& self, std::size_t begin, std::size_t end) -> std::int32_t {
    const auto index = static_cast<std::int32_t>(nodes.size());
    nodes.emplace_back();
    if (end - begin == 1) {
      nodes[static_cast<std::size_t>(index)].item = items[begin];
      return index;
    }
    Vec3 lo = centre[static_cast<std::size_t>(items[begin])], hi = lo;
    for (std::size_t k = begin; k < end; ++k) {
      lo = lo.cwiseMin(centre[static_cast<std::size_t>(items[k])]);
      hi = hi.cwiseMax(centre[static_cast<std::size_t>(items[k])]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(items.begin() + static_cast<std::ptrdiff_t>(begin),
                     items.begin() + static_cast<std::ptrdiff_t>(mid),
                     items.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](std::int32_t a, std::int32_t b) {
                       return centre[static_cast<std::size_t>(a)][axis] <
                              centre[static_cast<std::size_t>(b)][axis];
                     });
    const std::int32_t left = self(self, begin, mid);
    const std::int32_t right = self(self, mid, end);
    Node& node = nodes[static_cast<std::size_t>(index)];
    node.left = left;
    node.right = right;
    node.item = std::max(nodes[static_cast<std::size_t>(left)].item,
                         nodes[static_cast<std::size_t>(right)].item);
    return index;
  };
  split(split, 0, boxes.size());
  refit(boxes);
}

void SelfCollision::Tree::refit(std::span<const Box> boxes) {
  for (std::size_t k = nodes.size(); k-- > 0;) {
    Node& n = nodes[k];
    if (n.left < 0) {
      n.box = boxes[static_cast<std::size_t>(n.item)];
    } else {
      const Box& a = nodes[static_cast<std::size_t>(n.left)].box;
      const Box& b = nodes[static_cast<std::size_t>(n.right)].box;
      n.box.lo = a.lo.cwiseMin(b.lo);
      n.box.hi = a.hi.cwiseMax(b.hi);
    }
  }
}

template <class Visit>
void SelfCollision::Tree::query(const Box& box, Visit&& visit, std::int64_t after) const {
  if (nodes.empty()) return;
  std::array<std::int32_t, 128> stack;  // a median-split tree of 2^60 leaves is 61 deep
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes[static_cast<std::size_t>(stack[--top])];
    if (n.item <= after || !overlap(n.box.lo, n.box.hi, box.lo, box.hi)) continue;
    if (n.left < 0) {
      visit(static_cast<std::size_t>(n.item));
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

// ---- Set-up ----

void SelfCollision::addSurface(std::span<const std::array<std::uint32_t, 3>> triangles,
                               double thickness, std::span<const double> state) {
  if (!(thickness > 0) || !std::isfinite(thickness)) {
    throw std::invalid_argument("self-collision thickness must be positive and finite, got " +
                                formatNumber(thickness));
  }
  const std::size_t particles = state.size() / kParticleStride;
  std::vector<std::int64_t> local(particles, -1);
  for (std::size_t v = 0; v < particle_.size(); ++v)
    local[particle_[v]] = static_cast<std::int64_t>(v);
  for (const auto& tri : triangles) {
    std::array<std::uint32_t, 3> t{};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t p = tri[k];
      if (p >= particles) {
        throw std::invalid_argument("self-collision: triangle names particle " + std::to_string(p) +
                                    ", past the last");
      }
      if (local[p] < 0) {
        local[p] = static_cast<std::int64_t>(particle_.size());
        particle_.push_back(p);
        thickness_.push_back(thickness);
        start_.emplace_back(state[kParticleStride * p], state[kParticleStride * p + 1],
                            state[kParticleStride * p + 2]);
      }
      t[k] = static_cast<std::uint32_t>(local[p]);
      thickness_[t[k]] = std::max(thickness_[t[k]], thickness);
    }
    triangles_.push_back(t);
  }
  rebuild();
}

void SelfCollision::setMaxPasses(int passes) {
  if (passes < 1) throw std::invalid_argument("self-collision passes must be at least 1");
  maxPasses_ = passes;
}

void SelfCollision::rebuild() {
  edges_.clear();
  for (const auto& t : triangles_) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      edges_.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  const std::size_t n = particle_.size();
  vbar_.assign(n, Vec3::Zero());
  invMass_.assign(n, 0.0);
  vmass_.assign(n, 0.0);
  vpinned_.assign(n, 0);
  vertexBox_.resize(n);
  triangleBox_.resize(triangles_.size());
  edgeBox_.resize(edges_.size());
  zone_.resize(n);
  zoneTouched_.assign(n, 0);
  zoneMembers_.reserve(n);
  h_ = 1;
  grownVertexBox_.resize(n);
  grownTriangleBox_.resize(triangles_.size());
  grownEdgeBox_.resize(edges_.size());
  haveCandidates_ = false;
  // The margin of the candidate list: larger keeps a list through more motion, smaller keeps
  // fewer pairs in it (measured on the bench cloth: docs/cloth.md).
  skin_ =
      kSkin * (thickness_.empty() ? 0.0 : *std::max_element(thickness_.begin(), thickness_.end()));
  sweptBoxes(false, 1.0);
  triangleTree_.build(triangleBox_);
  edgeTree_.build(edgeBox_);
}

void SelfCollision::restart(std::span<const double> state) {
  haveCandidates_ = false;  // found for other positions
  for (std::size_t v = 0; v < particle_.size(); ++v)
    start_[v] = Eigen::Map<const Vec3>(state.data() + kParticleStride * particle_[v]);
}

void SelfCollision::particlesRemoved(std::span<const std::size_t> newIndex) {
  // Keep the surviving triangles and vertices, renumbered, and rebuild.
  std::vector<std::int64_t> keep(particle_.size(), -1);
  std::vector<std::uint32_t> particle;
  std::vector<double> thickness;
  std::vector<Vec3> start;
  for (std::size_t v = 0; v < particle_.size(); ++v) {
    if (newIndex[particle_[v]] == static_cast<std::size_t>(-1)) continue;
    keep[v] = static_cast<std::int64_t>(particle.size());
    particle.push_back(static_cast<std::uint32_t>(newIndex[particle_[v]]));
    thickness.push_back(thickness_[v]);
    start.push_back(start_[v]);
  }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (const auto& t : triangles_) {
    if (keep[t[0]] < 0 || keep[t[1]] < 0 || keep[t[2]] < 0) continue;
    triangles.push_back({static_cast<std::uint32_t>(keep[t[0]]),
                         static_cast<std::uint32_t>(keep[t[1]]),
                         static_cast<std::uint32_t>(keep[t[2]])});
  }
  particle_ = std::move(particle);
  thickness_ = std::move(thickness);
  start_ = std::move(start);
  triangles_ = std::move(triangles);
  rebuild();
}

// ---- Detection ----

void SelfCollision::sweptBoxes(bool swept, double padding) {
  // The boxes sweep each vertex's motion less the mean motion of all of them. Whether two
  // primitives come close depends only on their relative motion, which a common translation
  // does not change, so any pair that collides still has overlapping boxes; the narrow phase
  // works on the true motion. A cloth falling at speed v would otherwise sweep boxes v h long
  // (5 cm, five grid spacings of the 100 x 100 bench cloth), each overlapping dozens of
  // triangles that move with it.
  Vec3 common = Vec3::Zero();
  if (swept && !vbar_.empty()) {
    for (const Vec3& v : vbar_)
      common += v;
    common *= h_ / static_cast<double>(vbar_.size());
  }
  largestSweep_ = 0;
  for (std::size_t v = 0; v < particle_.size(); ++v) {
    const Vec3 pad = Vec3::Constant(padding * thickness_[v]);
    const Vec3 sweep = swept ? Vec3(h_ * vbar_[v] - common) : Vec3::Zero();
    largestSweep_ = std::max(largestSweep_, sweep.cwiseAbs().maxCoeff());
    const Vec3 end = start_[v] + sweep;
    vertexBox_[v] = {start_[v].cwiseMin(end) - pad, start_[v].cwiseMax(end) + pad};
  }
  unionBoxes(vertexBox_, triangleBox_, edgeBox_);
}

void SelfCollision::unionBoxes(std::span<const Box> vertex, std::span<Box> triangle,
                               std::span<Box> edge) const {
  for (std::size_t k = 0; k < triangles_.size(); ++k) {
    const auto& t = triangles_[k];
    Box& b = triangle[k];
    b = vertex[t[0]];
    for (std::size_t j = 1; j < 3; ++j) {
      b.lo = b.lo.cwiseMin(vertex[t[j]].lo);
      b.hi = b.hi.cwiseMax(vertex[t[j]].hi);
    }
  }
  for (std::size_t k = 0; k < edges_.size(); ++k) {
    const auto& e = edges_[k];
    edge[k] = {vertex[e[0]].lo.cwiseMin(vertex[e[1]].lo),
               vertex[e[0]].hi.cwiseMax(vertex[e[1]].hi)};
  }
}

Vec3 SelfCollision::meanVertexCentre() const {
  Vec3 centre = Vec3::Zero();
  for (const Box& b : vertexBox_)
    centre += 0.5 * (b.lo + b.hi);
  return centre / static_cast<double>(std::max<std::size_t>(vertexBox_.size(), 1));
}

bool SelfCollision::candidatesHold() const {
  if (!haveCandidates_) return false;
  const std::size_t n = vertexBox_.size();
  const Vec3 shift = meanVertexCentre() - grownCentre_;
  // Boxes that overlap now, moved alike by -shift, still overlap, and lie inside their grown
  // boxes with room to spare for the rounding of the shift: the grown boxes overlap, and the
  // pair is in the list. NaN fails every comparison, and the trees are walked.
  const double margin = 0.01 * skin_;
  int inside = 1;
  for (std::size_t v = 0; v < n; ++v) {
    const Box& b = vertexBox_[v];
    const Box& g = grownVertexBox_[v];
    for (Eigen::Index a = 0; a < 3; ++a) {
      inside &= static_cast<int>(b.lo[a] - shift[a] >= g.lo[a] + margin) &
                static_cast<int>(b.hi[a] - shift[a] <= g.hi[a] - margin);
    }
  }
  return inside != 0;
}

template <class PointTriangle, class EdgeEdge>
void SelfCollision::walk(std::span<const Box> vertex, std::span<const Box> triangle,
                         std::span<const Box> edge, PointTriangle&& pointTriangle,
                         EdgeEdge&& edgeEdge) {
  triangleTree_.refit(triangle);
  edgeTree_.refit(edge);
  for (std::size_t v = 0; v < vertex.size(); ++v) {
    const auto id = static_cast<std::uint32_t>(v);
    triangleTree_.query(vertex[v], [&](std::size_t k) {
      const auto& t = triangles_[k];
      if (t[0] == id || t[1] == id || t[2] == id) return;
      pointTriangle(id, static_cast<std::uint32_t>(k));
    });
  }
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const auto& a = edges_[e];
    edgeTree_.query(
        edge[e],
        [&](std::size_t f) {  // f > e: each pair once
          const auto& b = edges_[f];
          if (a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1]) return;
          edgeEdge(static_cast<std::uint32_t>(e), static_cast<std::uint32_t>(f));
        },
        static_cast<std::int64_t>(e));
  }
  ++walks_;
}

void SelfCollision::findCandidates() {
  const std::size_t n = vertexBox_.size();
  const Vec3 skin = Vec3::Constant(skin_);
  for (std::size_t v = 0; v < n; ++v)
    grownVertexBox_[v] = {vertexBox_[v].lo - skin, vertexBox_[v].hi + skin};
  grownCentre_ = meanVertexCentre();
  unionBoxes(grownVertexBox_, grownTriangleBox_, grownEdgeBox_);
  pointTriangleCandidates_.clear();
  edgeEdgeCandidates_.clear();
  walk(
      grownVertexBox_, grownTriangleBox_, grownEdgeBox_,
      [&](std::uint32_t v, std::uint32_t k) {
        pointTriangleCandidates_.push_back({v, k});
      },
      [&](std::uint32_t e, std::uint32_t f) {
        edgeEdgeCandidates_.push_back({e, f});
      });
  haveCandidates_ = true;
}

template <class Pair>
void SelfCollision::forEachCandidate(Pair&& pair) {
  const auto pointTriangle = [&](std::uint32_t vertex, std::uint32_t k) {
    const auto& t = triangles_[k];
    pair(PairKind::pointTriangle, std::array<std::uint32_t, 4>{vertex, t[0], t[1], t[2]});
  };
  const auto edgeEdge = [&](std::uint32_t e, std::uint32_t f) {
    const auto &p = edges_[e], &q = edges_[f];
    pair(PairKind::edgeEdge, std::array<std::uint32_t, 4>{p[0], p[1], q[0], q[1]});
  };
  if (!candidatesHold()) {
    // A mesh whose parts move by more than the margin in one step would make its list again
    // at every pass: walk the trees with the boxes of this pass, as without a list.
    if (!(largestSweep_ < skin_)) {
      haveCandidates_ = false;
      walk(vertexBox_, triangleBox_, edgeBox_, pointTriangle, edgeEdge);
      return;
    }
    findCandidates();
  }
  // The tree's leaf test, on the boxes of this pass.
  for (const auto& [vertex, k] : pointTriangleCandidates_) {
    const Box &a = vertexBox_[vertex], &b = triangleBox_[k];
    if (overlap(b.lo, b.hi, a.lo, a.hi)) pointTriangle(vertex, k);
  }
  for (const auto& [e, f] : edgeEdgeCandidates_) {
    const Box &a = edgeBox_[e], &b = edgeBox_[f];
    if (overlap(b.lo, b.hi, a.lo, a.hi)) edgeEdge(e, f);
  }
}

bool SelfCollision::impulse(const std::array<std::uint32_t, 4>& v, const Proximity& near,
                            double targetSpeed) {
  double relative = 0, weight = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    relative += near.weights[k] * vbar_[v[k]].dot(near.normal);
    weight += near.weights[k] * near.weights[k] * invMass_[v[k]];
  }
  if (relative >= targetSpeed || weight <= 0) return false;
  const double j = (targetSpeed - relative) / weight;  // N s, along the normal
  for (std::size_t k = 0; k < 4; ++k)
    vbar_[v[k]] += (near.weights[k] * j * invMass_[v[k]]) * near.normal;
  return true;
}

std::size_t SelfCollision::detect(double h, Pass pass, std::uint64_t& proximityImpulses) {
  const bool respond = pass != Pass::gather;
  // Proximity looks for pairs within the thickness at the start; continuous detection for
  // pairs that come within its tolerance along the motion, so its boxes are padded by that.
  sweptBoxes(true, pass == Pass::proximityAndRespond ? 1.0 : kContactTolerance);
  std::size_t count = 0;
  forEachCandidate([&](PairKind kind, const std::array<std::uint32_t, 4>& v) {
    if (!respond) {
      const std::uint32_t z = zoneOf(v[0]);
      if (zoneOf(v[1]) == z && zoneOf(v[2]) == z && zoneOf(v[3]) == z) return;
    }
    const double thickness =
        std::max({thickness_[v[0]], thickness_[v[1]], thickness_[v[2]], thickness_[v[3]]});
    const double tolerance = kContactTolerance * thickness;
    const std::array<Vec3, 4> x{start_[v[0]], start_[v[1]], start_[v[2]], start_[v[3]]};
    const Proximity atStart = pairProximity(kind, x);
    // 1. Proximity at the start (first pass): a repulsion, before the motion is checked.
    if (pass == Pass::proximityAndRespond && atStart.distance < thickness &&
        impulse(v, atStart, kSeparation * (thickness - atStart.distance) / h)) {
      ++proximityImpulses;
    }
    std::array<Vec3, 4> d;
    double reach = 0;  // bounds how much closer the pair can get (see the header of ccd.hpp)
    for (std::size_t k = 0; k < 4; ++k) {
      d[k] = h * vbar_[v[k]];
      reach = std::max(reach, (d[k] - d[0]).squaredNorm());
    }
    // The weights' magnitudes sum to 2 and to zero in sign, so no pair of points of the two
    // primitives comes closer over the motion than by 2 max |d_k - d_0|.
    if (atStart.distance - 2 * std::sqrt(reach) > tolerance) return;
    Impact impact;
    if (!continuousCollision(kind, x, d, tolerance, impact)) return;
    ++count;
    if (respond) {
      impulse(v, impact.proximity, kSeparation * thickness / h);
    } else {
      found_.push_back({kind, v, impact});
    }
  });
  return count;
}

// ---- Impact zones ----

std::uint32_t SelfCollision::zoneOf(std::uint32_t v) {
  std::uint32_t root = v;
  while (zone_[root] != root)
    root = zone_[root];
  while (zone_[v] != root) {  // full path compression
    const std::uint32_t next = zone_[v];
    zone_[v] = root;
    v = next;
  }
  return root;
}

bool SelfCollision::impactZones(double h, SelfCollisionStats& stats) {
  const std::size_t n = particle_.size();
  std::iota(zone_.begin(), zone_.end(), 0u);
  // Every round that finds a collision merges two zones at least, so at most n - 1 rounds
  // find one. After kZoneRounds rounds (a state gone wild, say) the whole mesh is made one
  // zone at once, in which nothing can collide.
  const std::size_t rounds = std::min<std::size_t>(n, kZoneRounds);
  for (std::size_t round = 0; round < rounds; ++round) {
    found_.clear();
    ++stats.collisionPasses;
    std::uint64_t unused = 0;
    if (detect(h, Pass::gather, unused) == 0) return true;
    for (const Found& f : found_) {
      for (std::size_t k = 1; k < 4; ++k) {
        const std::uint32_t a = zoneOf(f.v[0]), b = zoneOf(f.v[k]);
        if (a != b) zone_[std::max(a, b)] = std::min(a, b);
      }
    }
    // The members of the zones this round merged into, grouped by zone.
    for (std::uint32_t v = 0; v < n; ++v) {
      zoneOf(v);  // afterwards zone_[v] is v's root
      zoneTouched_[v] = 0;
    }
    for (const Found& f : found_)
      zoneTouched_[zone_[f.v[0]]] = 1;
    zoneMembers_.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (zoneTouched_[zone_[v]]) zoneMembers_.push_back(v);
    }
    std::sort(zoneMembers_.begin(), zoneMembers_.end(), [&](std::uint32_t a, std::uint32_t b) {
      const std::uint32_t za = zone_[a], zb = zone_[b];
      return za != zb ? za < zb : a < b;
    });
    for (std::size_t begin = 0; begin < zoneMembers_.size();) {
      std::size_t end = begin;
      const std::uint32_t root = zone_[zoneMembers_[begin]];
      while (end < zoneMembers_.size() && zone_[zoneMembers_[end]] == root)
        ++end;
      rigidify(std::span<const std::uint32_t>(zoneMembers_).subspan(begin, end - begin));
      stats.largestImpactZone = std::max<std::uint64_t>(stats.largestImpactZone, end - begin);
      begin = end;
    }
  }
  for (std::uint32_t v = 0; v < n; ++v)
    zone_[v] = 0;
  zoneMembers_.resize(n);
  std::iota(zoneMembers_.begin(), zoneMembers_.end(), 0u);
  rigidify(zoneMembers_);
  stats.largestImpactZone = std::max<std::uint64_t>(stats.largestImpactZone, n);
  return false;
}

void SelfCollision::rigidify(std::span<const std::uint32_t> members) {
  // A zone with a pinned particle moves with its pins (they do not move in a scene: it stays).
  Vec3 pinnedVelocity = Vec3::Zero();
  std::size_t pins = 0;
  for (std::uint32_t v : members) {
    if (vpinned_[v]) pinnedVelocity += vbar_[v], ++pins;
  }
  if (pins > 0) {
    pinnedVelocity /= static_cast<double>(pins);
    for (std::uint32_t v : members) {
      if (!vpinned_[v]) vbar_[v] = pinnedVelocity;
    }
    return;
  }
  double mass = 0;
  Vec3 centre = Vec3::Zero(), momentum = Vec3::Zero();
  for (std::uint32_t v : members) {
    mass += vmass_[v];
    centre += vmass_[v] * start_[v];
    momentum += vmass_[v] * vbar_[v];
  }
  centre /= mass;
  const Vec3 velocity = momentum / mass;
  Vec3 angular = Vec3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (std::uint32_t v : members) {
    const Vec3 r = start_[v] - centre;
    angular += vmass_[v] * r.cross(vbar_[v] - velocity);
    inertia += vmass_[v] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  // w = I^-1 L, by the pseudo-inverse (a zone on one line has no inertia about it).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  Vec3 omega = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const double lambda = eigen.eigenvalues()[k];
    if (lambda > 1e-12 * largest) {
      const Vec3 u = eigen.eigenvectors().col(k);
      omega += (u.dot(angular) / lambda) * u;
    }
  }
  for (std::uint32_t v : members)
    vbar_[v] = velocity + omega.cross(start_[v] - centre);
}

// ---- The step ----

SelfCollisionStats SelfCollision::apply(std::span<double> state, std::span<const double> mass,
                                        std::span<const double> inverseMass,
                                        std::span<const std::uint8_t> pinned, double h) {
  return resolve(state, mass, inverseMass, pinned, h, true);
}

SelfCollisionStats SelfCollision::applyCorrection(std::span<double> state,
                                                  std::span<const double> mass,
                                                  std::span<const double> inverseMass,
                                                  std::span<const std::uint8_t> pinned, double h) {
  return resolve(state, mass, inverseMass, pinned, h, false);
}

SelfCollisionStats SelfCollision::resolve(std::span<double> state, std::span<const double> mass,
                                          std::span<const double> inverseMass,
                                          std::span<const std::uint8_t> pinned, double h,
                                          bool proximity) {
  SelfCollisionStats stats;
  if (triangles_.empty()) return stats;
  if (!(h > 0) || !std::isfinite(h)) {
    throw std::invalid_argument("self-collision step must be positive, got " + formatNumber(h));
  }
  h_ = h;
  walks_ = 0;
  const std::size_t n = particle_.size();
  for (std::size_t v = 0; v < n; ++v) {
    const std::size_t p = particle_[v];
    const Eigen::Map<const Vec3> x1(state.data() + kParticleStride * p);
    vbar_[v] = (x1 - start_[v]) / h;
    vpinned_[v] = pinned[p];
    invMass_[v] = pinned[p] ? 0.0 : inverseMass[p];
    vmass_[v] = mass[p];
  }
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const Clock::time_point begin = Clock::now();
  // 1. Proximity, with the first pass of 2. continuous detection (one traversal for both);
  // then more passes until one finds nothing, where the first counts only if it applied no
  // repulsion either (that changed velocities the pass had checked); 3. impact zones if
  // that does not settle.
  bool settled = false;
  for (int pass = 0; pass < maxPasses_ && !settled; ++pass) {
    ++stats.collisionPasses;
    const std::uint64_t repulsed = stats.proximityImpulses;
    const std::size_t found =
        detect(h, pass == 0 && proximity ? Pass::proximityAndRespond : Pass::respond,
               stats.proximityImpulses);
    stats.collisionImpulses += found;
    settled = found == 0 && stats.proximityImpulses == repulsed;
  }
  const Clock::time_point collisionEnd = Clock::now();
  stats.collisionSeconds = seconds(begin, collisionEnd);
  if (!settled) {
    ++stats.impactZoneSteps;
    impactZones(h, stats);
    stats.zoneSeconds = seconds(collisionEnd, Clock::now());
  }
  // The positions follow the average velocities; the end velocities change as they did.
  for (std::size_t v = 0; v < n; ++v) {
    const std::size_t p = particle_[v];
    Eigen::Map<Vec3> x1(state.data() + kParticleStride * p);
    Eigen::Map<Vec3> v1(state.data() + kParticleStride * p + 3);
    if (!pinned[p]) {
      const Vec3 old = (x1 - start_[v]) / h;
      v1 += vbar_[v] - old;
      x1 = start_[v] + h * vbar_[v];
    }
    start_[v] = x1;
  }
  stats.broadPhaseWalks = walks_;
  return stats;
}

}  // namespace phase
