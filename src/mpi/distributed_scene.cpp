#include "phase/mpi/distributed_scene.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/explicit_rk.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/symplectic.hpp"
#include "phase/ode/threads.hpp"

namespace phase::mpi {
namespace {

// A migrating particle: id, x, v, mass, pinned, expiresAt, bornAt, and what the contacts of an
// implicit step remember of it (held in the last step, the impulse then).
constexpr std::size_t kPacked = 13;
// The slabs are cut again (at the quantiles of the emitted particles' x) when the fullest
// rank holds more than this times the mean, and the scene has at least kRecutMinimum emitted
// particles per rank; at most about kRecutSample x values cross the network for it.
constexpr double kRecutImbalance = 1.25;
constexpr long kRecutMinimum = 64;
constexpr std::size_t kRecutSample = 1 << 14;

void pack(std::vector<double>& out, std::uint64_t id, const Particle& p,
          const ParticleSystem::ContactMemory& memory) {
  out.insert(out.end(),
             {static_cast<double>(id), p.position.x(), p.position.y(), p.position.z(),
              p.velocity.x(), p.velocity.y(), p.velocity.z(), p.mass, p.pinned ? 1.0 : 0.0,
              p.expiresAt, p.bornAt, memory.held ? 1.0 : 0.0, memory.impulse});
}

ParticleSystem::ContactMemory unpackContactMemory(const double* v) {
  return {v[11] != 0, v[12]};
}

Particle unpack(const double* v, std::uint64_t& id) {
  id = static_cast<std::uint64_t>(v[0]);
  Particle p;
  p.position = Vec3(v[1], v[2], v[3]);
  p.velocity = Vec3(v[4], v[5], v[6]);
  p.mass = v[7];
  p.pinned = v[8] != 0;
  p.expiresAt = v[9];
  p.bornAt = v[10];
  return p;
}

}  // namespace

int SlabPartition::owner(double x) const {
  return static_cast<int>(std::upper_bound(bounds.begin(), bounds.end(), x) - bounds.begin());
}

SlabPartition SlabPartition::atQuantiles(std::vector<double> xs, int ranks) {
  SlabPartition slabs;
  const std::size_t n = xs.size();
  if (n == 0) {
    slabs.bounds.assign(static_cast<std::size_t>(std::max(ranks - 1, 0)), 0.0);
    return slabs;
  }
  std::sort(xs.begin(), xs.end());
  for (int r = 1; r < ranks; ++r) {
    const std::size_t k = std::min(n - 1, static_cast<std::size_t>(r) * n / ranks);
    // Between two particles, so that a column of equal x stays together.
    slabs.bounds.push_back(k == 0 ? xs[0] : 0.5 * (xs[k - 1] + xs[k]));
  }
  return slabs;
}

SlabPartition SlabPartition::of(const Scene& scene, int ranks) {
  SlabPartition slabs;
  const ParticleSystem& ps = *scene.particles;
  const std::size_t n = ps.particleCount();
  if (n > 0) {
    std::vector<double> xs(n);
    for (std::size_t i = 0; i < n; ++i)
      xs[i] = ps.state()[6 * i];
    slabs = atQuantiles(std::move(xs), ranks);
  } else {
    double lo = 0, hi = 0;
    bool any = false;
    for (const Emitter& e : scene.emitters) {
      const double a = e.options().position.x() - e.options().radius;
      const double b = e.options().position.x() + e.options().radius;
      lo = any ? std::min(lo, a) : a;
      hi = any ? std::max(hi, b) : b;
      any = true;
    }
    for (int r = 1; r < ranks; ++r)
      slabs.bounds.push_back(lo + (hi - lo) * r / ranks);
  }
  return slabs;
}

DistributedScene::DistributedScene(Scene& scene, std::unique_ptr<Scene> mirror)
    : scene_(scene),
      local_(*[&] {
        if (scene.particles == nullptr) {
          throw std::invalid_argument(scene.source +
                                      ": phase run under mpirun needs a particle scene");
        }
        return scene.particles;
      }()),
      mirror_(std::move(mirror)),
      rank_(worldRank()),
      size_(worldSize()) {
  slabs_ = SlabPartition::of(scene, size_);
  actsBetweenSteps_ = scene.actsBetweenSteps();
  clothActs_ = !local_.strainLimiter().empty() || !local_.selfCollision().empty();
  initialCount_ = local_.particleCount();
  nextId_ = initialCount_;

  // Owners by first position; then who needs whom: for every coupled pair across a cut, each
  // end is a ghost on the other's rank.
  std::vector<int> owner(initialCount_);
  for (std::size_t i = 0; i < initialCount_; ++i)
    owner[i] = slabs_.owner(local_.state()[6 * i]);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (const auto& force : local_.forces())
    force->addJacobianCouplings(pairs);
  std::vector<std::vector<std::uint32_t>> send(size_), receive(size_);
  for (const auto& [a, b] : pairs) {
    if (owner[a] == owner[b]) continue;
    for (const auto& [mine, theirs] : {std::pair{a, b}, std::pair{b, a}}) {
      if (owner[mine] != rank_) continue;
      send[owner[theirs]].push_back(mine);
      receive[owner[theirs]].push_back(theirs);
    }
  }
  std::vector<std::uint8_t> keep(initialCount_, 0);
  for (std::size_t i = 0; i < initialCount_; ++i)
    keep[i] = owner[i] == rank_ ? 1 : 0;
  for (auto& list : receive) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    for (std::uint32_t j : list)
      keep[j] = 1;
    ghostCount_ += list.size();
  }
  for (auto& list : send) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  // Local indices: the kept particles in global order.
  std::vector<std::uint32_t> localOf(initialCount_, 0);
  std::vector<std::size_t> removed;
  for (std::size_t i = 0; i < initialCount_; ++i) {
    if (keep[i] != 0) {
      localOf[i] = static_cast<std::uint32_t>(id_.size());
      if (owner[i] == rank_) staticOwned_.push_back(static_cast<std::uint32_t>(id_.size()));
      id_.push_back(i);
    } else {
      removed.push_back(i);
    }
  }
  if (!removed.empty()) local_.removeParticles(removed);
  initialLocal_ = id_.size();
  for (int p = 0; p < size_; ++p) {
    if (send[p].empty() && receive[p].empty()) continue;
    Peer peer;
    peer.rank = p;
    for (std::uint32_t i : send[p])
      peer.send.push_back(localOf[i]);
    for (std::uint32_t j : receive[p])
      peer.receive.push_back(localOf[j]);
    peers_.push_back(std::move(peer));
  }
  for (const Peer& p : peers_) {
    haloLocal_.insert(haloLocal_.end(), p.receive.begin(), p.receive.end());
    for (std::uint32_t j : p.receive)
      local_.setGhost(j, true);
  }
  reindex();
}

void DistributedScene::reindex() {
  owned_ = staticOwned_;
  for (std::size_t i = initialLocal_; i < local_.particleCount(); ++i)
    owned_.push_back(static_cast<std::uint32_t>(i));
  ownedIds_.resize(owned_.size());
  ownedAt_.assign(local_.particleCount(), std::numeric_limits<std::uint32_t>::max());
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    ownedIds_[k] = id_[owned_[k]];
    ownedAt_[owned_[k]] = static_cast<std::uint32_t>(k);
  }
  x_.resize(local_.dimension());
  f_.resize(local_.dimension());
}

std::size_t DistributedScene::ghostDoublesSent() const {
  std::size_t n = 0;
  for (const Peer& p : peers_)
    n += 6 * p.send.size();
  return n;
}

std::size_t DistributedScene::ghostMessages() const {
  std::size_t n = 0;
  for (const Peer& p : peers_)
    n += p.send.empty() ? 0 : 1;
  return n;
}

void DistributedScene::getState(std::span<double> X) const {
  requireSize(X.size(), dimension(), "DistributedScene::getState");
  const auto s = local_.state();
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::copy_n(s.begin() + 6 * owned_[k], 6, X.begin() + 6 * k);
}

void DistributedScene::setState(std::span<const double> X) {
  requireSize(X.size(), dimension(), "DistributedScene::setState");
  const auto s = local_.stateData();
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::copy_n(X.begin() + 6 * k, 6, s.begin() + 6 * owned_[k]);
}

void DistributedScene::evaluateDerivatives(std::span<const double> X, double t,
                                           std::span<double> dXdt) const {
  requireSize(X.size(), dimension(), "DistributedScene::evaluateDerivatives (X)");
  requireSize(dXdt.size(), dimension(), "DistributedScene::evaluateDerivatives (dXdt)");
  if (owned_.size() == local_.particleCount()) {  // no ghosts here: the local system as it is
    local_.evaluateDerivatives(X, t, dXdt);
    return;
  }
  pullGhosts(X);
  local_.evaluateDerivatives(x_, t, f_);
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::copy_n(f_.begin() + 6 * owned_[k], 6, dXdt.begin() + 6 * k);
}

void DistributedScene::pullGhosts(std::span<const double> X) const {
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::copy_n(X.begin() + 6 * k, 6, x_.begin() + 6 * owned_[k]);
  // The ghosts' states from their owners (one message each way per peer), in the halo's order.
  receiveBuffer_.resize(6 * haloLocal_.size());
  exchangeHalo(X, receiveBuffer_, 6);
  for (std::size_t h = 0; h < haloLocal_.size(); ++h)
    std::copy_n(receiveBuffer_.begin() + static_cast<std::ptrdiff_t>(6 * h), 6,
                x_.begin() + 6 * haloLocal_[h]);
}

void DistributedScene::gather(std::span<const double> owned, std::vector<double>& out) {
  const int mine = static_cast<int>(owned_.size());
  counts_.assign(size_, 0);
  MPI_Gather(&mine, 1, MPI_INT, counts_.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  displacements_.assign(size_ + 1, 0);
  for (int r = 0; r < size_; ++r)
    displacements_[r + 1] = displacements_[r] + counts_[r];
  const auto total = static_cast<std::size_t>(displacements_[size_]);
  gatheredIds_.resize(rank_ == 0 ? total : 0);
  static_assert(sizeof(std::uint64_t) == sizeof(unsigned long long));
  MPI_Gatherv(ownedIds_.data(), mine, MPI_UNSIGNED_LONG_LONG, gatheredIds_.data(), counts_.data(),
              displacements_.data(), MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<int> counts6(size_), displacements6(size_);
  for (int r = 0; r < size_; ++r) {
    counts6[r] = 6 * counts_[r];
    displacements6[r] = 6 * displacements_[r];
  }
  gathered_.resize(rank_ == 0 ? 6 * total : 0);
  MPI_Gatherv(owned.data(), 6 * mine, MPI_DOUBLE, gathered_.data(), counts6.data(),
              displacements6.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank_ != 0) {
    out.clear();
    return;
  }
  order_.resize(total);
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  std::sort(order_.begin(), order_.end(),
            [&](std::size_t a, std::size_t b) { return gatheredIds_[a] < gatheredIds_[b]; });
  out.resize(6 * total);
  for (std::size_t k = 0; k < total; ++k)
    std::copy_n(gathered_.begin() + static_cast<std::ptrdiff_t>(6 * order_[k]), 6,
                out.begin() + static_cast<std::ptrdiff_t>(6 * k));
  // Who sent each: rank r's particles are at [displacements_[r], displacements_[r + 1]).
  owners_.resize(total);
  sortedIds_.resize(total);
  for (std::size_t k = 0; k < total; ++k) {
    const auto at = static_cast<int>(order_[k]);
    owners_[k] =
        static_cast<int>(std::upper_bound(displacements_.begin(), displacements_.end(), at) -
                         displacements_.begin() - 1);
    sortedIds_[k] = gatheredIds_[order_[k]];
  }
}

void DistributedScene::actOnWholeCloth(SceneRunStats& stats, double t0, double t1) {
  std::vector<double> mine(dimension());
  getState(mine);
  gather(mine, globalState_);
  std::string runaway;  // rank 0's reason when the cloth ran away
  if (rank_ == 0) {
    ParticleSystem& whole = *mirror_->particles;
    if (whole.dimension() != globalState_.size())
      throw std::logic_error("cloth: the mirror of the scene lost count of particles");
    whole.setState(globalState_);
    try {  // as on one process, on the whole cloth
      actOnCloth(whole, t0, t1, stats);
    } catch (const SceneDiverged& e) {
      runaway = e.what();
    }
    // Back in the order gathered, for the scatter.
    const auto s = whole.state();
    for (std::size_t k = 0; k < order_.size(); ++k)
      std::copy_n(s.begin() + static_cast<std::ptrdiff_t>(6 * k), 6,
                  gathered_.begin() + static_cast<std::ptrdiff_t>(6 * order_[k]));
  }
  // Every rank ends the run alike (SceneDiverged) when the cloth ran away.
  int reasonLength = static_cast<int>(runaway.size());
  MPI_Bcast(&reasonLength, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (reasonLength > 0) {
    runaway.resize(static_cast<std::size_t>(reasonLength));
    MPI_Bcast(runaway.data(), reasonLength, MPI_CHAR, 0, MPI_COMM_WORLD);
    throw SceneDiverged(t1, runaway);
  }
  std::vector<int> counts6(size_), displacements6(size_);
  for (int r = 0; r < size_; ++r) {
    counts6[r] = 6 * counts_[r];
    displacements6[r] = 6 * displacements_[r];
  }
  MPI_Scatterv(gathered_.data(), counts6.data(), displacements6.data(), MPI_DOUBLE, mine.data(),
               static_cast<int>(mine.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  setState(mine);
}

void DistributedScene::migrate(std::size_t firstBorn, double t1, std::uint64_t& expired,
                               std::uint64_t& moved) {
  std::vector<std::vector<double>> outgoing(size_);
  std::vector<std::size_t> remove;
  for (std::size_t i = initialLocal_; i < local_.particleCount(); ++i) {
    const Particle p = local_.particle(i);
    const int owner = slabs_.owner(p.position.x());
    const bool born = i >= firstBorn;  // on every rank alike: kept by its slab's rank only
    if (p.expiresAt <= t1) {           // removed, counted once: by its owner
      if (!born || owner == rank_) ++expired;
      remove.push_back(i);
    } else if (owner != rank_) {
      if (!born) {
        pack(outgoing[owner], id_[i], p, local_.contactMemory(i));
        ++moved;
      }
      remove.push_back(i);
    }
  }
  // Counts, then the particles, to every rank (most are empty).
  std::vector<int> sendCounts(size_), receiveCounts(size_), sendOffsets(size_),
      receiveOffsets(size_);
  std::vector<double> sendBuffer;
  for (int r = 0; r < size_; ++r) {
    sendCounts[r] = static_cast<int>(outgoing[r].size());
    sendOffsets[r] = static_cast<int>(sendBuffer.size());
    sendBuffer.insert(sendBuffer.end(), outgoing[r].begin(), outgoing[r].end());
  }
  MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    receiveOffsets[r] = total;
    total += receiveCounts[r];
  }
  std::vector<double> receiveBuffer(static_cast<std::size_t>(total));
  MPI_Alltoallv(sendBuffer.data(), sendCounts.data(), sendOffsets.data(), MPI_DOUBLE,
                receiveBuffer.data(), receiveCounts.data(), receiveOffsets.data(), MPI_DOUBLE,
                MPI_COMM_WORLD);
  if (!remove.empty()) {
    local_.removeParticles(remove);
    std::size_t kept = initialLocal_, next = 0;
    for (std::size_t i = initialLocal_; i < id_.size(); ++i) {
      if (next < remove.size() && remove[next] == i) {
        ++next;
        continue;
      }
      id_[kept++] = id_[i];
    }
    id_.resize(kept);
  }
  for (std::size_t k = 0; k + kPacked <= receiveBuffer.size(); k += kPacked) {
    std::uint64_t id = 0;
    const std::size_t i = local_.addParticle(unpack(receiveBuffer.data() + k, id));
    local_.setContactMemory(i, unpackContactMemory(receiveBuffer.data() + k));
    id_.push_back(id);
  }
}

void DistributedScene::recutIfUnbalanced(std::size_t firstBorn) {
  if (size_ < 2) return;
  // The emitted particles each rank has kept since the last migration (births of this step
  // are on every rank alike and go where the new cut puts them).
  const int mine = static_cast<int>(firstBorn - initialLocal_);
  std::vector<int>& counts = recutCounts_;  // checked every step: kept, not allocated
  counts.resize(static_cast<std::size_t>(size_));
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const long total = std::accumulate(counts.begin(), counts.end(), 0L);
  const long most = *std::max_element(counts.begin(), counts.end());
  if (total < kRecutMinimum * size_ || static_cast<double>(most) * size_ <= kRecutImbalance * total)
    return;
  // Every stride-th particle's x from each rank (the same stride everywhere, so that each
  // rank's share of the sample is its share of the particles), gathered in rank order: every
  // rank sorts the same numbers and cuts alike.
  const std::size_t stride =
      std::max<std::size_t>(1, static_cast<std::size_t>(total) / kRecutSample);
  std::vector<double> sample;
  for (std::size_t i = initialLocal_; i < firstBorn; i += stride)
    sample.push_back(local_.state()[6 * i]);
  const int sampled = static_cast<int>(sample.size());
  std::vector<int> sizes(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
  MPI_Allgather(&sampled, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int all = 0;
  for (int r = 0; r < size_; ++r) {
    offsets[static_cast<std::size_t>(r)] = all;
    all += sizes[static_cast<std::size_t>(r)];
  }
  std::vector<double> xs(static_cast<std::size_t>(all));
  MPI_Allgatherv(sample.data(), sampled, MPI_DOUBLE, xs.data(), sizes.data(), offsets.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  slabs_ = SlabPartition::atQuantiles(std::move(xs), size_);
  ++recuts_;
}

SceneRunStats DistributedScene::actBetweenSteps(double t0, double t1, bool& changed) {
  SceneRunStats acted;
  // Colliders act on each particle alone: each rank on its own (and its ghosts, which the
  // next exchange overwrites).
  const std::uint64_t projectedBefore = local_.contactStats().failSafeProjections;
  const std::size_t contacts = scene_.colliders.resolve(local_, t1);
  const std::uint64_t projected = local_.contactStats().failSafeProjections - projectedBefore;
  if (clothActs_) actOnWholeCloth(acted, t0, t1);
  const std::size_t firstBorn = local_.particleCount();
  for (Emitter& emitter : scene_.emitters)
    acted.born += emitter.emit(local_, t0, t1);
  for (std::size_t i = firstBorn; i < local_.particleCount(); ++i)
    id_.push_back(nextId_++);
  std::uint64_t expired = 0, moved = 0;
  // Collective: every rank of a scene with emitters takes part, with particles to move or not.
  if (!scene_.emitters.empty()) {
    recutIfUnbalanced(firstBorn);
    migrate(firstBorn, t1, expired, moved);
  }
  reindex();
  if (mirror_ != nullptr) {  // the whole scene follows the births and deaths
    for (Emitter& emitter : mirror_->emitters)
      emitter.emit(*mirror_->particles, t0, t1);
    mirror_->particles->removeExpired(t1);
  }
  // Rank 0 acted on the cloth (the others' counts are zero there); the sums are alike on every
  // rank, so every rank resets its method alike.
  double sums[11] = {static_cast<double>(contacts),
                     static_cast<double>(acted.strainCorrections),
                     static_cast<double>(acted.strainSweeps),
                     static_cast<double>(acted.strainUnconverged),
                     static_cast<double>(expired),
                     static_cast<double>(moved),
                     static_cast<double>(acted.selfCollisionImpulses),
                     static_cast<double>(acted.impactZoneSteps),
                     static_cast<double>(acted.strainCollisionRounds),
                     static_cast<double>(acted.stepsPastStrainLimit),
                     static_cast<double>(projected)};
  sumOverProcesses(sums);
  acted.contacts = static_cast<std::uint64_t>(sums[0]);
  acted.strainCorrections = static_cast<std::uint64_t>(sums[1]);
  acted.strainSweeps = static_cast<std::uint64_t>(sums[2]);
  acted.strainUnconverged = static_cast<std::uint64_t>(sums[3]);
  acted.expired = static_cast<std::uint64_t>(sums[4]);
  migrated_ += static_cast<std::uint64_t>(sums[5]);
  acted.selfCollisionImpulses = static_cast<std::uint64_t>(sums[6]);
  acted.impactZoneSteps = static_cast<std::uint64_t>(sums[7]);
  acted.strainCollisionRounds = static_cast<std::uint64_t>(sums[8]);
  acted.stepsPastStrainLimit = static_cast<std::uint64_t>(sums[9]);
  acted.failSafeProjections = static_cast<std::uint64_t>(sums[10]);
  changed = acted.acted() || sums[5] > 0;
  return acted;
}

void DistributedScene::checkMethod(const SceneSettings& s) {
  // The Runge-Kutta family and the symplectic splittings need f alone, and baraff_witkin
  // takes the halo (SplitMechanicalSystem). The other implicit methods factor a whole
  // Jacobian (LU), which no rank holds.
  const auto stepper = makeStepper(s.integrator, s.options);
  const Stepper* p = stepper.get();
  if (dynamic_cast<const ExplicitRungeKutta*>(p) == nullptr &&
      dynamic_cast<const SymplecticStepper*>(p) == nullptr &&
      dynamic_cast<const BaraffWitkin*>(p) == nullptr) {
    throw std::invalid_argument("integrator '" + s.integrator +
                                "' does not run on a state split among ranks: under mpirun "
                                "use an explicit or adaptive Runge-Kutta method (rk4, dopri5, "
                                "dop853, ...), a symplectic one (verlet, ...) or baraff_witkin");
  }
}

SceneRunResult DistributedScene::run(const DistributedFrameObserver& frame,
                                     const StepObserver& afterStep) {
  const SceneSettings& s = scene_.settings;
  checkSettings(s);
  if (s.threads > 0) setThreads(s.threads);
  checkMethod(s);
  auto stepper = makeStepper(s.integrator, s.options);
  // As runScene: the contacts of an implicit step's solve from its first step on.
  if (!scene_.colliders.empty()) local_.setContactColliders(&scene_.colliders);
  IntegrateOptions options;
  options.rtol = s.rtol;
  options.atol = s.atol;
  options.outputTimes = frameTimes(s.duration, s.fps);
  std::vector<double> global;
  options.observer = [&](double t, std::span<const double> X) {
    gather(X, global);
    frame({t, global, X, ownedIds_, owners_, sortedIds_});
  };
  SceneRunResult result;
  std::uint64_t stepsActed = 0;  // for a run that SceneDiverged ends
  double lastGood = 0;
  if (actsBetweenSteps_) {
    options.adaptive = false;
    options.dt = s.dt;
    options.stepsEndOnOutputTimes = true;
    options.betweenSteps = [&](double t0, double t1) {
      bool changed = false;
      result.scene += actBetweenSteps(t0, t1, changed);
      ++stepsActed;
      lastGood = t1;
      if (afterStep) afterStep(t1);
      return changed;
    };
  } else {
    options.dt = isAdaptive(s.integrator) ? 0.0 : s.dt;
    if (afterStep) {
      options.betweenSteps = [&](double, double t1) {
        afterStep(t1);
        return false;
      };
    }
  }
  const std::uint64_t evaluationsBefore = stepper->evaluations();
  try {
    static_cast<IntegrateResult&>(result) = integrate(*this, *stepper, 0.0, s.duration, options);
  } catch (const SceneDiverged& e) {  // thrown on every rank alike (actOnWholeCloth)
    result.t = lastGood;
    result.status = IntegrateStatus::failed;
    result.failure = IntegrateFailure::diverged;
    result.stats.steps = stepsActed;
    result.stats.evaluations = stepper->evaluations() - evaluationsBefore;
    result.message = divergenceMessage(e.t, stepsActed + 1) + "; " + e.what();
  }
  return result;
}

}  // namespace phase::mpi
