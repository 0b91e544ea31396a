#pragma once
/// \file
/// A particle scene split among MPI ranks by space (docs/architecture.md, "Across machines").
///
/// Every rank loads the whole scene, then keeps its part: the space is cut into slabs along x
/// (SlabPartition), a rank owns the particles of its slab and keeps, as ghosts, copies of the
/// particles that a force couples to one of its own (a spring across the cut: Force::
/// addJacobianCouplings). Its OdeSystem is the state of its own particles only; before each
/// evaluation of f the ghosts' states come from their owners (one message per neighbour), so
/// f of an owned particle is the same sum, in the same order, as in the one-rank run.
///
/// The particles of the loaded scene keep the rank of their first slab (the forces that name
/// them were built there); emitted particles, which no force names, belong to the slab they
/// are in and migrate between steps. When they drift so that one rank holds more than 1.25
/// times the mean, the slabs are cut again at their quantiles of x (recuts()). Every rank runs the
/// emitters alike (the same random sequence) and keeps the births in its slab. Global ids are the
/// one-rank run's order (particles of the scene, then births), so gathered states match that run's
/// columns.
///
/// It is also a MechanicalSystem over its own particles and a SplitMechanicalSystem whose halo
/// is its ghosts, so that the Baraff–Witkin step runs on it: the force Jacobians of the local
/// system (own particles and ghosts) give the own blocks and their coupling to the ghosts, and
/// the halo's values of a vector come from the ghosts' owners, one message per peer and product.
/// A ghost is marked as one in the local system (ParticleSystem::setGhost), so that only its
/// owner holds its contacts.
///
/// What stays serial: the cloth strain limiter (a Gauss–Seidel sweep over all links with a
/// momentum correction per cloth) runs on rank 0 on the gathered state, and rank 0 keeps a
/// mirror of the whole scene for it and for the energy of the frames.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <mpi.h>

#include "phase/mpi/communicator.hpp"
#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/split_system.hpp"
#include "phase/scene/run_scene.hpp"
#include "phase/scene/scene.hpp"

namespace phase::mpi {

/// Slabs along x: rank r owns [bounds[r-1], bounds[r]) (the first and last are unbounded).
struct SlabPartition {
  std::vector<double> bounds;  ///< size - 1 increasing cuts
  int owner(double x) const;
  /// Cuts at the quantiles of the scene's particles' x (equal counts per rank); a scene that
  /// starts empty is cut evenly across its emitters' birth balls.
  static SlabPartition of(const Scene& scene, int ranks);
  /// Cuts at the quantiles of `xs` (equal counts per rank); all zero for no values.
  static SlabPartition atQuantiles(std::vector<double> xs, int ranks);
};

/// A frame as integrate() reports it, gathered: `global` (rank 0 only; empty elsewhere) is the
/// state of every particle in global-id order, as the one-rank run would report it; `owned`
/// and `ids` are this rank's particles (its VTK piece).
struct DistributedFrame {
  double t = 0;
  std::span<const double> global;      ///< rank 0: the whole state, by global particle id
  std::span<const double> owned;       ///< this rank's particles
  std::span<const std::uint64_t> ids;  ///< of this rank's particles
  /// Rank 0 (empty on the others): for each particle of `global`, the rank that owns it and
  /// its global id.
  std::span<const int> owners;
  std::span<const std::uint64_t> globalIds;
};
using DistributedFrameObserver = std::function<void(const DistributedFrame&)>;

class DistributedScene final : public OdeSystem,
                               public WorldReduction,
                               public MechanicalSystem,
                               public SplitMechanicalSystem {
 public:
  /// `scene`: the whole scene as loaded on this rank; it is cut down to this rank's part.
  /// `mirror`: on rank 0 a second copy of the whole scene (null on the others). Throws
  /// std::invalid_argument for a scene without particles.
  DistributedScene(Scene& scene, std::unique_ptr<Scene> mirror);

  /// Runs the scene with its settings, like runScene, on every rank. The methods offered are
  /// those that need nothing but f and the reductions (the explicit and adaptive Runge–Kutta
  /// family, the symplectic splittings) and baraff_witkin; others throw std::invalid_argument
  /// naming the method.
  SceneRunResult run(const DistributedFrameObserver& frame, const StepObserver& afterStep = {});
  /// Throws run()'s std::invalid_argument for a method that needs more than f.
  static void checkMethod(const SceneSettings& settings);

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// The whole scene (rank 0), for energies and exports; null on other ranks.
  const Scene* mirror() const { return mirror_.get(); }
  /// Dimension of the whole scene at the start (as the one-rank run reports it).
  std::size_t globalInitialDimension() const { return 6 * initialCount_; }
  /// This rank's particles and ghosts now.
  std::size_t ownedCount() const { return owned_.size(); }
  std::size_t ghostCount() const { return ghostCount_; }
  /// Mass of the k-th owned particle (in the order of the state and of DistributedFrame::ids).
  double ownedMass(std::size_t k) const { return local_.mass(owned_[k]); }
  /// Doubles this rank sends per evaluation of f (ghost states), and in how many messages.
  std::size_t ghostDoublesSent() const;
  std::size_t ghostMessages() const;
  /// Particles that moved from one rank to another between steps, over all ranks, so far.
  std::uint64_t migrated() const { return migrated_; }
  /// Times the slabs were cut again because the emitted particles had drifted: a rank held more
  /// than 1.25 times the mean (checked every step; the cut moves to their quantiles of x).
  std::uint64_t recuts() const { return recuts_; }
  /// The slabs now (alike on every rank).
  const SlabPartition& slabs() const { return slabs_; }

  std::size_t dimension() const override { return 6 * owned_.size(); }
  void getState(std::span<double> X) const override;
  void setState(std::span<const double> X) override;
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override;

  // MechanicalSystem over the own particles (3 DOFs each, in the order of the state).
  std::size_t blockWidth() const override { return 3; }
  void massDiagonal(std::span<double> m) const override;
  void constraintFilter(std::span<double> s) const override;
  bool hasForceJacobians() const override { return local_.hasForceJacobians(); }
  /// The couplings among own particles (those to ghosts: haloCouplings()).
  Eigen::SparseMatrix<double> forceJacobianPattern() const override;
  /// Collective (the ghosts' states come from their owners).
  void forceJacobians(std::span<const double> X, double t, Eigen::SparseMatrix<double>& dFdq,
                      Eigen::SparseMatrix<double>& dFdv, ForceJacobianMode mode) const override;
  bool hasForceJacobianBlocks() const override { return local_.hasForceJacobianBlocks(); }
  /// Collective (the ghosts' states come from their owners).
  void forceJacobianBlocks(std::span<const double> X, double t, BlockSparseMatrix& dFdq,
                           BlockSparseMatrix& dFdv, ForceJacobianMode mode) const override;
  bool hasBlockConstraints() const override { return local_.hasBlockConstraints(); }
  void blockConstraints(std::span<const double> X, std::span<const double> dXdt, double t, double h,
                        const BlockConstraints& out) const override;
  void constraintImpulses(std::span<const double> X, std::span<const double> impulse) override;

  // SplitMechanicalSystem: the halo is the ghosts, in the order of the peers' messages.
  std::size_t haloBlockCount() const override { return haloLocal_.size(); }
  std::vector<std::array<std::uint32_t, 2>> haloCouplings() const override;
  /// From the local Jacobians of the last forceJacobianBlocks() or forceJacobians(), which must
  /// have been called with the same X (the same array), t and mode (std::logic_error
  /// otherwise).
  void haloJacobianBlocks(std::span<const double> X, double t, std::span<double> dFdq,
                          std::span<double> dFdv, ForceJacobianMode mode) const override;
  void exchangeHalo(std::span<const double> own, std::span<double> halo,
                    std::size_t perBlock) const override;

 private:
  /// x_ = the local state with the own particles' from X and the ghosts' from their owners.
  /// Collective.
  void pullGhosts(std::span<const double> X) const;
  /// The local system's force Jacobians at X (own states; ghosts pulled) into localDFdq_ and
  /// localDFdv_. Collective.
  void localJacobians(std::span<const double> X, double t, ForceJacobianMode mode) const;
  /// What acts between steps, distributed: colliders on each rank, the strain limit on rank
  /// 0, births kept where they are born, migration, expiry. Collective.
  SceneRunStats actBetweenSteps(double t0, double t1, bool& changed);
  /// The strain limit and self-collision (actOnCloth) on rank 0's mirror of the whole cloth;
  /// throws SceneDiverged on every rank when the cloth ran away in the step t0 -> t1.
  void actOnWholeCloth(SceneRunStats& stats, double t0, double t1);
  void migrate(std::size_t firstBorn, double t1, std::uint64_t& expired, std::uint64_t& moved);
  /// Collective: cuts the slabs again where the emitted particles kept so far, [initialLocal_,
  /// firstBorn) on each rank, are spread unevenly (recuts()); migrate() then moves them.
  void recutIfUnbalanced(std::size_t firstBorn);
  /// Owned particles' states to rank 0, in global-id order there (`out`, rank 0 only), with
  /// the counts and order each rank sent (for scattering back).
  void gather(std::span<const double> owned, std::vector<double>& out);
  void reindex();

  Scene& scene_;
  ParticleSystem& local_;
  std::unique_ptr<Scene> mirror_;
  SlabPartition slabs_;
  int rank_ = 0, size_ = 1;
  std::size_t initialCount_ = 0;            // particles in the loaded scene
  std::size_t initialLocal_ = 0;            // of them, kept here: local indices [0, initialLocal_)
  std::uint64_t nextId_ = 0;                // the next birth's global id
  std::vector<std::uint64_t> id_;           // per local particle
  std::vector<std::uint32_t> staticOwned_;  // owned among [0, initialLocal_)
  std::vector<std::uint32_t> owned_;        // local indices of owned particles, in order
  std::vector<std::uint64_t> ownedIds_;
  std::size_t ghostCount_ = 0;
  bool actsBetweenSteps_ = false;
  bool clothActs_ = false;  // a strain limit or self-collision (rank 0, on the mirror)
  std::uint64_t migrated_ = 0;
  std::uint64_t recuts_ = 0;
  std::vector<int> recutCounts_;  // recutIfUnbalanced's per-rank counts
  // Ghost exchange with each peer: local indices of the particles sent (owned here) and of
  // the ghosts received, in increasing global id on both sides.
  struct Peer {
    int rank = 0;
    std::vector<std::uint32_t> send, receive;
  };
  std::vector<Peer> peers_;
  std::vector<std::uint32_t> haloLocal_;  // local index of each halo block (ghost)
  std::vector<std::uint32_t> ownedAt_;    // per local particle: its place in owned_, or npos
  // The local system's force Jacobians (own particles and ghosts, full storage), the state and
  // settings they were taken at, and where the own pattern's blocks are in them.
  mutable BlockSparseMatrix localDFdq_, localDFdv_;
  mutable const double* jacobianState_ = nullptr;
  mutable double jacobianTime_ = 0;
  mutable ForceJacobianMode jacobianMode_ = ForceJacobianMode::exact;
  mutable std::vector<std::size_t> ownBlockSource_;
  mutable std::uint64_t ownBlockStructure_ = 0, ownBlockLocalStructure_ = 0;
  mutable std::vector<std::size_t> haloSource_;  // of each halo coupling, in the local ones
  mutable std::uint64_t haloSourceStructure_ = 0;
  // blockConstraints() and constraintImpulses() on the local system.
  mutable std::vector<double> localFilter_, localChange_, localPosition_, localForce_, localTrial_,
      localImpulse_;
  mutable std::vector<double> x_, f_, sendBuffer_, receiveBuffer_;
  mutable std::vector<MPI_Request> requests_;
  // Gathering (rank 0): per-rank counts and the order of the ids gathered.
  std::vector<int> counts_, displacements_;
  std::vector<std::uint64_t> gatheredIds_, sortedIds_;
  std::vector<std::size_t> order_;
  std::vector<int> owners_;  // rank 0: of each particle of the last gather, in global order
  std::vector<double> gathered_, globalState_;
};

}  // namespace phase::mpi
