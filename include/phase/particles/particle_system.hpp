#pragma once
/// \file
/// A system of 3-D point masses under composable forces: the lecture's particle system.
///
/// State layout: [x1, v1, x2, v2, ...], 6N contiguous doubles. f(X, t) = [v1, F1/m1, ...],
/// where F_i sums every force's share; a pinned particle has zero derivative.
///
/// It is also a MechanicalSystem (blocks of width 3, one per particle; pinned particles are the
/// fixed degrees of freedom), so symplectic, implicit and Baraff–Witkin methods can use its
/// masses and its forces' analytic Jacobians without knowing it is made of particles. A force
/// without a Jacobian is treated explicitly there (its Jacobian taken as zero).
///
/// It is a JacobianProvider too, for its sparsity pattern only: whatever must be differenced
/// (a method asked for coloured differences) is differenced by colouring, never densely.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "phase/ode/jacobian.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/state_view.hpp"
#include "phase/particles/force.hpp"
#include "phase/particles/particle_state.hpp"
#include "phase/particles/physical_system.hpp"
#include "phase/particles/self_collision.hpp"
#include "phase/particles/strain_limit.hpp"

namespace phase {

class Colliders;

/// What the colliders did to a particle system, counted since it was made.
struct ContactStats {
  /// Particle-steps held by a contact inside an implicit step (blockConstraints).
  std::uint64_t solveContacts = 0;
  /// Particles the between-step projection (Colliders::resolve) found inside a collider and
  /// put back: the fail-safe's work where the contacts are in the solve, all of the contact
  /// handling for the methods that do not honour block constraints (explicit ones).
  std::uint64_t failSafeProjections = 0;
};

struct Particle {
  Vec3 position = Vec3::Zero();  ///< m
  Vec3 velocity = Vec3::Zero();  ///< m/s
  double mass = 1;               ///< kg, > 0
  bool pinned = false;           ///< a pinned particle never moves
  /// Simulated time (s) at which the particle is removed by removeExpired(); never by default.
  double expiresAt = std::numeric_limits<double>::infinity();
  /// Simulated time (s) at which an emitter made the particle; NaN for one that was not
  /// emitted (present from the start). Exports give emitted particles an age from it.
  double bornAt = std::numeric_limits<double>::quiet_NaN();
};

/// Three particle indices of a surface triangle (cloth), counter-clockwise seen from its front.
using Triangle = std::array<std::uint32_t, 3>;

/// A named surface made of particles (a cloth), for exports that keep surfaces apart: its
/// triangles are triangles()[firstTriangle, firstTriangle + triangleCount), and each of its
/// particles has texture coordinates (u, v) in [0, 1] (a cloth's column and row, scaled).
struct Surface {
  std::string name;  ///< unique in the system; letters, digits, '_', '-', '.'
  std::size_t firstTriangle = 0;
  std::size_t triangleCount = 0;
  std::vector<std::uint32_t> particles;   ///< the particles the surface is made of
  std::vector<std::array<double, 2>> uv;  ///< uv[k] belongs to particles[k]
};

/// It offers its state in place (StateView): the state is one contiguous vector, so steppers
/// that use the view advance it without copying it out and back.
class ParticleSystem : public PhysicalSystem,
                       public MechanicalSystem,
                       public JacobianProvider,
                       public StateView {
 public:
  /// Adds a particle and returns its index. Throws std::invalid_argument for a mass that is
  /// not positive and finite or a non-finite position or velocity.
  std::size_t addParticle(const Particle& particle);

  /// Adds a force and returns it for further set-up. Throws std::invalid_argument when the
  /// force names a particle that does not exist.
  template <class F>
  F& addForce(std::unique_ptr<F> force) {
    F& ref = *force;
    addForceImpl(std::move(force));
    return ref;
  }

  std::size_t particleCount() const { return mass_.size(); }
  Particle particle(std::size_t i) const;
  bool pinned(std::size_t i) const { return pinned_[i] != 0; }
  void setPinned(std::size_t i, bool pinned);
  /// Marks particle i as a ghost: a copy of a particle that another process advances
  /// (phase::mpi::DistributedScene), its state written from there. Forces read it as any
  /// other; the contacts of the solve (blockConstraints) and the colliders' projection
  /// (Colliders::resolve) skip it, so that a contact is held and counted once, by the
  /// particle's owner. Default false.
  void setGhost(std::size_t i, bool ghost);
  bool ghost(std::size_t i) const { return ghost_[i] != 0; }
  double mass(std::size_t i) const { return mass_[i]; }
  std::span<const double> masses() const { return mass_; }
  const std::vector<std::unique_ptr<Force>>& forces() const { return forces_; }

  /// The current state, for reading without a copy.
  std::span<const double> state() const { return state_; }

  /// Moves particle i in the current state (collision response, dragging with the mouse).
  void setPosition(std::size_t i, const Vec3& position);
  void setVelocity(std::size_t i, const Vec3& velocity);

  /// Removes the particles whose expiresAt <= t and returns how many. The dimension shrinks;
  /// forces drop or renumber what referred to them (Force::particlesRemoved).
  std::size_t removeExpired(double t);

  /// Removes the particles with the given indices (any order, no duplicates).
  void removeParticles(std::vector<std::size_t> indices);

  /// The surface mesh, for drawing and for aerodynamic forces. Indices must exist.
  void addTriangle(const Triangle& triangle);
  const std::vector<Triangle>& triangles() const { return triangles_; }

  /// Names a range of triangles and their particles as one surface and returns its index.
  /// Throws std::invalid_argument for a name that is empty, taken or has other characters than
  /// letters, digits, '_', '-', '.', a triangle range past triangles(), a particle that does
  /// not exist or appears twice, a uv outside [0, 1] or a uv list of another length.
  std::size_t addSurface(Surface surface);
  /// Throws addSurface's std::invalid_argument when `name` cannot name a new surface.
  void checkSurfaceName(const std::string& name) const;
  /// The surfaces in the order they were added. Removing particles drops them from their
  /// surface with their uv, and the triangle ranges follow the triangles that remain.
  const std::vector<Surface>& surfaces() const { return surfaces_; }

  /// The links whose stretch is limited between steps (a cloth's structural and shear
  /// springs); removing particles drops and renumbers them too.
  StrainLimiter& strainLimiter() { return strainLimiter_; }
  const StrainLimiter& strainLimiter() const { return strainLimiter_; }
  /// Applies the strain limiter to the current state (pinned particles as infinite mass).
  StrainLimitStats limitStrain() {
    return strainLimiter_.apply(state_, mass_, inverseMass_, pinned_);
  }

  /// The surfaces that collide with themselves (and each other) between steps (a cloth's
  /// self_collision); removing particles renumbers them too.
  SelfCollision& selfCollision() { return selfCollision_; }
  const SelfCollision& selfCollision() const { return selfCollision_; }
  /// Resolves the self-collisions of the step of length h that ended in the current state
  /// (SelfCollision::apply; it remembers where the step started from its last call).
  SelfCollisionStats resolveSelfCollisions(double h) {
    return selfCollision_.apply(state_, mass_, inverseMass_, pinned_, h);
  }
  /// Resolves the self-collisions of what changed the state since the last of these calls
  /// (SelfCollision::applyCorrection: a strain-limit correction after the step's resolution).
  SelfCollisionStats resolveSelfCollisionsOfCorrection(double h) {
    return selfCollision_.applyCorrection(state_, mass_, inverseMass_, pinned_, h);
  }

  /// The colliders whose contacts implicit steps that honour block constraints (baraff_witkin)
  /// put inside their solve (Baraff & Witkin 1998, section 5; see blockConstraints()); null:
  /// none. Not owned: they must outlive the steps, or be detached with nullptr first.
  /// runScene and stepScene attach a scene's colliders before its first step, and
  /// Colliders::resolve() attaches the colliders it is called with.
  void setContactColliders(const Colliders* colliders) { contactColliders_ = colliders; }
  const Colliders* contactColliders() const { return contactColliders_; }
  const ContactStats& contactStats() const { return contactStats_; }
  /// Adds n projections to contactStats().failSafeProjections (Colliders::resolve does).
  void countFailSafeProjections(std::size_t n) { contactStats_.failSafeProjections += n; }
  /// What the contacts of the solve remember of a particle from the last step: whether one
  /// held it, and its normal impulse then (N s), for the release test of the next step
  /// (blockConstraints). It follows the particle when others are added or removed; a particle
  /// moved into another system (phase::mpi's migration) takes it along with these two.
  struct ContactMemory {
    bool held = false;
    double impulse = 0;
  };
  ContactMemory contactMemory(std::size_t i) const;
  void setContactMemory(std::size_t i, const ContactMemory& memory);
  /// The contacts held in the solve since the last call (Colliders::resolve reports them).
  std::size_t takeSolveContactsSinceResolve() {
    const std::uint64_t since = contactStats_.solveContacts - reportedSolveContacts_;
    reportedSolveContacts_ = contactStats_.solveContacts;
    return static_cast<std::size_t>(since);
  }

  /// When an emitter made particle i (Particle::bornAt), NaN for one that was not emitted.
  double bornAt(std::size_t i) const { return bornAt_[i]; }

  std::size_t dimension() const override { return state_.size(); }
  void getState(std::span<double> X) const override;
  void setState(std::span<const double> X) override;
  void evaluateDerivatives(std::span<const double> X, double t,
                           std::span<double> dXdt) const override;
  Energy energy(std::span<const double> X) const override;

  // StateView: the state vector itself; nothing is derived from it, so a change needs nothing.
  std::span<double> stateData() override { return state_; }
  void stateChanged() override {}

  // MechanicalSystem
  std::size_t blockWidth() const override { return 3; }
  void massDiagonal(std::span<double> m) const override;
  void constraintFilter(std::span<double> s) const override;
  /// Always true: the forces with an analytic Jacobian (Force::hasJacobian) add it, and the
  /// others are treated explicitly, their share in f but not in dF/dq, dF/dv. Implicit methods
  /// therefore never refuse a particle system, but a stiff force without a Jacobian limits
  /// their stable step as it would an explicit method's.
  bool hasForceJacobians() const override { return true; }
  /// The names of the forces without a Jacobian, which implicit methods treat explicitly, in
  /// the order they were added; empty when every force has one.
  std::vector<std::string_view> explicitForces() const;
  /// 3x3 blocks on the diagonal and for every pair the forces couple (Force::
  /// addJacobianCouplings, asked of every force, with or without a Jacobian).
  Eigen::SparseMatrix<double> forceJacobianPattern() const override;
  void forceJacobians(std::span<const double> X, double t, Eigen::SparseMatrix<double>& dFdx,
                      Eigen::SparseMatrix<double>& dFdv, ForceJacobianMode mode) const override;
  /// Offered whenever forceJacobians() is (the forces write 3x3 blocks either way).
  bool hasForceJacobianBlocks() const override { return hasForceJacobians(); }
  void forceJacobianBlocks(std::span<const double> X, double t, BlockSparseMatrix& dFdx,
                           BlockSparseMatrix& dFdv, ForceJacobianMode mode) const override;
  /// True when contact colliders are attached (setContactColliders) and there is one.
  bool hasBlockConstraints() const override;
  /// The contacts of the step (Baraff & Witkin 1998, sections 5 and 6). A free particle at
  /// signed distance d from a collider (outward normal n, collider velocity u_c at t + h) is
  /// held when it is inside (d < 0), would reach the surface by its velocity alone
  /// (d + h (v - u_c) . n <= 0), or lies within kContactDistance of it, these two unless
  /// that contact pulled it in over the last step (constraintImpulses: released, section
  /// 5.3); and, on a later pass of the step, when the trial end state is inside (a ghost never
  /// is: its owner holds it). Of several
  /// colliders, the one it approaches fastest. A held particle ends the step on the surface: its
  /// relative normal velocity is set to -max(d, 0) / h (z along n, S = I - n n^T), and one inside
  /// is moved out by y = -d n (position alteration), not by a velocity that would throw it off
  /// afterwards. Coulomb friction with the collider's coefficient mu, against the normal
  /// velocity change dn of the contact (the last step's impulse / m where it held and pushed,
  /// else the predicted one): when the predicted tangential relative velocity is at most
  /// mu dn the particle sticks (static friction: S = 0, its velocity the collider's);
  /// otherwise it slides under a force mu m dn / h against its tangential velocity, taken
  /// explicitly (a friction force, not a filter). Counted in contactStats().solveContacts.
  void blockConstraints(std::span<const double> X, std::span<const double> dXdt, double t, double h,
                        const BlockConstraints& out) const override;
  /// Keeps the normal impulse of each held particle for the release test of the next step.
  void constraintImpulses(std::span<const double> X, std::span<const double> impulse) override;
  /// m: a free particle this close to a collider is held by it in the solve.
  static constexpr double kContactDistance = 1e-3;

  // JacobianProvider: the pattern of df/dX only (the values come from the force Jacobians).
  /// Per particle i: dx_i'/dv_i, and dv_i'/dx_j, dv_i'/dv_j for i itself and every particle j
  /// the forces couple to it (forceJacobianPattern), so the non-zeros per row are bounded by
  /// the couplings, not by the particle count. Called again when the dimension changes.
  Eigen::SparseMatrix<double> jacobianPattern() const override;
  /// False: the analytic Jacobian comes through MechanicalSystem (forceJacobians).
  bool hasJacobian() const override { return false; }

 private:
  void addForceImpl(std::unique_ptr<Force> force);
  void addForceJacobians(std::span<const double> X, double t, ForceJacobian& jacobian) const;
  /// (i, i) for every particle, then the pairs the forces couple (duplicates possible).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> couplings() const;

  std::vector<double> state_;  // [x1, v1, ...]
  std::vector<double> mass_;
  std::vector<double> inverseMass_;
  std::vector<std::uint8_t> pinned_;
  std::vector<std::uint8_t> ghost_;
  std::vector<double> expiresAt_;
  std::vector<double> bornAt_;
  std::vector<Triangle> triangles_;
  std::vector<Surface> surfaces_;
  std::vector<std::unique_ptr<Force>> forces_;
  StrainLimiter strainLimiter_;
  SelfCollision selfCollision_;
  const Colliders* contactColliders_ = nullptr;
  // Counted by blockConstraints(), a const query of the step; nothing else reads it there.
  mutable ContactStats contactStats_;
  std::uint64_t reportedSolveContacts_ = 0;
  // Per particle, for the contacts of the solve: held in this step (by blockConstraints,
  // between its passes), held in the last one, its normal impulse then (N s), the normal.
  mutable std::vector<std::uint8_t> contactHeld_;
  mutable std::vector<std::uint8_t> contactHeldLast_;
  mutable std::vector<double> contactImpulse_;
  mutable std::vector<Vec3> contactNormal_;
};

}  // namespace phase
