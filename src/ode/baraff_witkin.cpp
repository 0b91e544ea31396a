#include "phase/ode/baraff_witkin.hpp"

#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "block_jacobi.hpp"
#include "block_sweeps.hpp"
#include "option_reader.hpp"
#include "phase/ode/algebra.hpp"
#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/reduction.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/split_system.hpp"
#include "phase/ode/threads.hpp"
#include "stepper_families.hpp"

namespace phase {
namespace {
// Values per chunk of the vector loops shared among threads (threads.hpp).
constexpr std::size_t kGrain = 8192;

/// out = a b for w x w row-major blocks (out overlaps neither).
void multiplyBlocks(const double* a, const double* b, double* out, std::size_t w) {
  for (std::size_t r = 0; r < w; ++r) {
    for (std::size_t c = 0; c < w; ++c) {
      double sum = 0;
      for (std::size_t l = 0; l < w; ++l)
        sum += a[r * w + l] * b[l * w + c];
      out[r * w + c] = sum;
    }
  }
}
}  // namespace

struct BaraffWitkin::Matrices {
  // The force Jacobians in the block layout of A (upper blocks); a system without
  // forceJacobianBlocks() fills the compressed pair, which is then copied into the blocks.
  BlockSparseMatrix dFdq, dFdv, A;
  Eigen::SparseMatrix<double> compressedDFdq, compressedDFdv;
  bool writesBlocks = false;
  detail::BlockJacobi preconditioner;
  // The step's constraint filter S (whole DOFs and the system's block constraints), and what
  // the block constraints add: the velocity change z, the position change y and a force.
  detail::BlockFilter filter;
  std::vector<double> velocityChange, positionChange, force;
  std::vector<double> fullRhs, reaction, trial;  // b before A z; A dv - b; a trial end state
  // The filter, z, y and force of a pass solved to the trial tolerance, to tell whether its
  // refinement needs A and b assembled again.
  std::vector<double> looseConstraints;
  bool constrained = false;  // this step has block constraints
  // A split system's coupling to its halo (SplitMechanicalSystem): per coupled pair {own
  // block, halo block}, the w x w blocks of dF/dq, dF/dv and A (filtered as A is), the halo's
  // filter blocks, and the halo's values of the vector being multiplied.
  const SplitMechanicalSystem* split = nullptr;
  std::vector<std::array<std::uint32_t, 2>> halo;
  std::vector<double> haloDFdq, haloDFdv, haloA, haloFilter, haloValues;

  /// y += C x_halo for the coupling blocks C (haloDFdq, haloDFdv or haloA), the halo's values
  /// of x from their owners; nothing without a split system. Collective.
  void addHaloProduct(const std::vector<double>& blocks, std::span<const double> x,
                      std::span<double> y) {
    if (split == nullptr) return;
    const std::size_t w = A.blockWidth();
    split->exchangeHalo(x, haloValues, w);
    for (std::size_t k = 0; k < halo.size(); ++k) {
      const double* C = blocks.data() + k * w * w;
      const double* xh = haloValues.data() + halo[k][1] * w;
      double* yo = y.data() + halo[k][0] * w;
      for (std::size_t r = 0; r < w; ++r) {
        double sum = 0;
        for (std::size_t c = 0; c < w; ++c)
          sum += C[r * w + c] * xh[c];
        yo[r] += sum;
      }
    }
  }
  /// The products of the whole system's rows that this process owns: y = A x, dF/dq x, dF/dv x.
  void multiplyA(std::span<const double> x, std::span<double> y) {
    A.multiply(x, y);
    addHaloProduct(haloA, x, y);
  }
  void multiplyDFdq(std::span<const double> x, std::span<double> y) {
    dFdq.multiply(x, y);
    addHaloProduct(haloDFdq, x, y);
  }
  void multiplyDFdv(std::span<const double> x, std::span<double> y) {
    dFdv.multiply(x, y);
    addHaloProduct(haloDFdv, x, y);
  }

  std::array<std::span<const double>, 4> constraintParts() {
    return {filter.values(), velocityChange, positionChange, force};
  }
  std::size_t constraintSize() {
    std::size_t size = 0;
    for (const auto part : constraintParts())
      size += part.size();
    return size;
  }
  /// Keeps the block constraints in looseConstraints (resized only when the system's size is
  /// new).
  void keepConstraints() {
    looseConstraints.resize(constraintSize());
    double* saved = looseConstraints.data();
    for (const auto part : constraintParts())
      saved = std::copy(part.begin(), part.end(), saved);
  }
  /// Whether the block constraints are those kept (on every process). Collective.
  bool sameConstraints() {
    bool same = constraintSize() == looseConstraints.size();
    const double* saved = looseConstraints.data();
    for (const auto part : constraintParts()) {
      if (!same) break;
      same = std::equal(part.begin(), part.end(), saved);
      saved += part.size();
    }
    return globalAll(same);
  }
};

BaraffWitkin::BaraffWitkin(const BaraffWitkinOptions& options)
    : options_(options), matrices_(std::make_shared<Matrices>()) {
  if (!(options.cgTolerance > 0))
    throw std::invalid_argument("baraff_witkin: cgTolerance must be > 0");
  if (!(options.cgTrialTolerance >= 0) || !std::isfinite(options.cgTrialTolerance))
    throw std::invalid_argument("baraff_witkin: cgTrialTolerance must be >= 0");
  if (options.cgMaxIterations < 0) {
    throw std::invalid_argument("baraff_witkin: cgMaxIterations must be >= 0");
  }
}

void BaraffWitkin::setUp(const MechanicalSystem& system, std::size_t n) {
  const std::size_t w = system.blockWidth();
  if (w == 0 || n % (2 * w) != 0) {
    throw std::invalid_argument(
        "baraff_witkin: dimension is not a multiple of twice the block width");
  }
  if (w > 16) {  // the symmetric block storage and its sweeps keep one block row in registers
    throw std::invalid_argument("baraff_witkin: block width " + std::to_string(w) +
                                " is not supported (at most 16)");
  }
  n_ = n;
  const std::size_t dofs = n / 2;
  Matrices& m = *matrices_;
  Eigen::SparseMatrix<double> pattern = system.forceJacobianPattern();
  pattern.makeCompressed();
  if (pattern.rows() != static_cast<Eigen::Index>(dofs) || pattern.cols() != pattern.rows()) {
    throw std::invalid_argument(
        "baraff_witkin: forceJacobianPattern() must be (dimension()/2) squared");
  }
  // A and the definite Jacobians are symmetric: their upper blocks are enough, and the CG
  // product then reads half the memory.
  m.A.build(pattern, w, BlockStorage::upper);
  m.dFdq = m.A;
  m.dFdv = m.A;
  m.writesBlocks = system.hasForceJacobianBlocks();
  if (m.writesBlocks) {
    m.compressedDFdq = {};
    m.compressedDFdv = {};
  } else {
    m.compressedDFdq = pattern;
    m.compressedDFdv = std::move(pattern);
  }
  X_.resize(n);
  f_.resize(n);
  for (auto* v : {&mass_, &filter_, &v_, &force_, &b_, &dv_, &kv_, &r_, &c_, &q_, &s_, &y_, &t_})
    v->assign(dofs, 0.0);
  m.filter.resize(dofs / w, w);
  for (auto* v : {&m.velocityChange, &m.positionChange, &m.force, &m.fullRhs, &m.reaction})
    v->assign(system.hasBlockConstraints() ? dofs : 0, 0.0);
  m.trial.assign(system.hasBlockConstraints() ? n : 0, 0.0);
  m.split = dynamic_cast<const SplitMechanicalSystem*>(&system);
  m.halo.clear();
  if (m.split != nullptr) {
    if (!m.writesBlocks) {
      throw std::invalid_argument(
          "baraff_witkin: a split system must write its force Jacobians as blocks");
    }
    m.halo = m.split->haloCouplings();
    const std::size_t haloBlocks = m.split->haloBlockCount();
    for (const auto& [own, far] : m.halo) {
      if (own >= dofs / w || far >= haloBlocks)
        throw std::invalid_argument("baraff_witkin: a halo coupling names a block out of range");
    }
    for (auto* v : {&m.haloDFdq, &m.haloDFdv, &m.haloA})
      v->assign(m.halo.size() * w * w, 0.0);
    m.haloFilter.assign(haloBlocks * w * w, 0.0);
    m.haloValues.assign(haloBlocks * w, 0.0);
  }
  lastStep_ = 0;  // no warm start from another system's dv
}

void BaraffWitkin::step(OdeSystem& system, double t, double h) {
  requireStepSize(h);
  const auto* mechanical = dynamic_cast<const MechanicalSystem*>(&system);
  if (mechanical == nullptr || !mechanical->hasForceJacobians()) {
    throw std::invalid_argument(
        "integrator 'baraff_witkin' needs a mechanical system (masses and force Jacobians, "
        "see MechanicalSystem); this system is not one, or cannot linearise its forces: "
        "choose backward_euler or rosenbrock23, which need only f");
  }
  // A split system's sums and choices go over every process, called from integrate() or not.
  const ReductionScope reductions(
      activeReduction() != nullptr ? activeReduction() : dynamic_cast<const Reduction*>(&system));
  const std::size_t n = system.dimension();
  const bool sameSystem = n == n_ && system_ == &system;
  if (!sameSystem) setUp(*mechanical, n);
  // Every process drops the warm start when one has another layout (a split system's
  // particles moved between its processes), so that all start CG alike.
  if (!globalAll(sameSystem)) lastStep_ = 0;
  system_ = &system;
  const std::size_t w = mechanical->blockWidth();
  const std::size_t dofs = n / 2;
  auto q = [w](std::size_t d) { return (d / w) * 2 * w + d % w; };

  system.getState(X_);
  system.evaluateDerivatives(X_, t, f_);
  ++evaluations_;
  mechanical->massDiagonal(mass_);
  mechanical->constraintFilter(filter_);
  Matrices& m = *matrices_;
  m.filter.fromDofFilter(filter_);
  m.constrained = mechanical->hasBlockConstraints();
  if (m.writesBlocks) {
    mechanical->forceJacobianBlocks(X_, t, m.dFdq, m.dFdv, ForceJacobianMode::definite);
    if (m.split != nullptr) {
      m.split->haloJacobianBlocks(X_, t, m.haloDFdq, m.haloDFdv, ForceJacobianMode::definite);
    }
  } else {
    mechanical->forceJacobians(X_, t, m.compressedDFdq, m.compressedDFdv,
                               ForceJacobianMode::definite);
    m.dFdq.assign(m.compressedDFdq);
    m.dFdv.assign(m.compressedDFdv);
  }
  ++counters_.jacobians;
  for (std::size_t d = 0; d < dofs; ++d) {
    v_[d] = X_[q(d) + w];
    force_[d] = mass_[d] * f_[q(d) + w];  // F = M a
  }
  if (m.constrained) {
    if (m.velocityChange.size() != dofs) {  // the system began to offer them after setUp
      for (auto* v : {&m.velocityChange, &m.positionChange, &m.force, &m.fullRhs, &m.reaction})
        v->assign(dofs, 0.0);
      m.trial.assign(n, 0.0);
    }
    for (auto* v : {&m.velocityChange, &m.positionChange, &m.force})
      std::fill(v->begin(), v->end(), 0.0);
  }

  // The initial guess: the last step's dv scaled to this step (dv is about h times an
  // acceleration), or zero.
  const double scale = options_.warmStart && lastStep_ > 0 ? h / lastStep_ : 0.0;
  for (std::size_t d = 0; d < dofs; ++d)
    dv_[d] = scale == 0.0 ? 0.0 : scale * dv_[d];
  lastIterations_ = 0;
  lastConstraintPasses_ = 0;
  lastRefinements_ = 0;
  double held = 0;
  // With block constraints, a pass solves with the constraints so far; the system then sees
  // the state the step would end in (trial) and may add constraints (a particle the step
  // would take into a collider), and the step is solved again, at most kMaxPasses times.
  // The first pass is solved only to cgTrialTolerance: its dv serves to find the constraints.
  // When the next trial adds none, the step is solved on from there to cgTolerance, and its
  // end state tried once more. (With later passes loose too, the last pass, which no trial
  // checks, moved particles into a collider: 31 fail-safe projections in the cloth bench's 2 s
  // of 100 x 100 cloth, against 1.)
  constexpr int kMaxPasses = 3;
  const double trialTolerance = std::max(options_.cgTrialTolerance, options_.cgTolerance);
  bool loose = false;  // the last solve stopped at trialTolerance
  for (;;) {
    bool refine = false;
    ++lastConstraintPasses_;
    if (m.constrained) {
      const std::span<const double> trial =
          lastConstraintPasses_ == 1 ? std::span<const double>() : std::span<const double>(m.trial);
      mechanical->blockConstraints(
          X_, f_, t, h, {m.filter.values(), m.velocityChange, m.positionChange, m.force, trial});
      for (std::size_t d = 0; d < dofs; ++d) {  // a fixed DOF stays fixed, whatever was written
        if (filter_[d] != 0.0) continue;
        m.velocityChange[d] = m.positionChange[d] = m.force[d] = 0;
        const auto S = m.filter.values();
        for (std::size_t c = 0; c < w; ++c)
          S[(d / w) * w * w + (d % w) * w + c] = S[(d / w) * w * w + c * w + d % w] = 0;
      }
      m.filter.classify();
      double now = 0;  // summed over every process, so that each decides alike
      for (std::size_t b = 0; b < dofs / w; ++b) {
        if (m.filter.kind(b) == detail::BlockFilter::identity) continue;
        bool free = false;  // held by a block constraint, not only fixed
        for (std::size_t c = 0; c < w; ++c)
          free = free || filter_[b * w + c] != 0.0;
        now += free ? 1 : 0;
      }
      now = globalSum(now);
      if (lastConstraintPasses_ > 1 && now == held) {  // nothing new: the last pass stands
        --lastConstraintPasses_;
        if (!loose) break;
        refine = true;  // ... once solved to cgTolerance
        ++lastRefinements_;
      }
      held = now;
    }
    // A refinement assembles again only where the system wrote its constraints anew otherwise
    // for the trial (the same number held, but a friction force or a static/sliding choice may
    // differ); else A and b are those of the loose pass.
    if (!refine || !m.sameConstraints()) {
      assemble(h);
      ++counters_.factorizations;
    }
    // dv = S y + z: S removes z (it lies in the constrained directions) and keeps S y.
    m.filter.apply(dv_, dv_);
    loose = m.constrained && !refine && lastConstraintPasses_ == 1 &&
            trialTolerance > options_.cgTolerance;
    const double tolerance = loose ? trialTolerance : options_.cgTolerance;
    const bool sweeps =
        options_.preconditioner == BaraffWitkinPreconditioner::symmetricGaussSeidel &&
        globalAll(m.preconditioner.allDefinite());
    const auto [iterations, reached] = sweeps ? solveEisenstat(tolerance) : solve(tolerance);
    loose = loose && !reached;
    if (loose) m.keepConstraints();
    lastIterations_ += iterations;
    ++counters_.linearSolves;
    counters_.linearIterations += static_cast<std::uint64_t>(iterations);
    if (!m.constrained) break;
    // dv = S y + z: the filter once more, so that the constrained directions get exactly z
    // (the iterates leave them only by rounding).
    m.filter.apply(dv_, dv_);
    for (std::size_t d = 0; d < dofs; ++d)
      dv_[d] += m.velocityChange[d];
    if (lastConstraintPasses_ == kMaxPasses) break;
    std::copy(X_.begin(), X_.end(), m.trial.begin());
    for (std::size_t d = 0; d < dofs; ++d) {
      if (filter_[d] == 0.0) continue;
      const double v1 = v_[d] + dv_[d];
      m.trial[q(d) + w] = v1;
      m.trial[q(d)] += h * v1 + m.positionChange[d];
    }
  }
  lastStep_ = h;
  lastConstrainedBlocks_ = static_cast<std::size_t>(held);
  if (m.constrained) {
    // The constraints' impulse, A dv - b with A and b unfiltered and b before the prescribed
    // change: M dv - h dF/dv dv - h^2 dF/dq dv - b.
    m.multiplyDFdv(dv_, kv_);
    m.multiplyDFdq(dv_, t_);
    for (std::size_t d = 0; d < dofs; ++d)
      m.reaction[d] = mass_[d] * dv_[d] - h * kv_[d] - h * h * t_[d] - m.fullRhs[d];
    if (auto* reacting = dynamic_cast<MechanicalSystem*>(&system))
      reacting->constraintImpulses(X_, m.reaction);
  }
  for (std::size_t d = 0; d < dofs; ++d) {
    if (filter_[d] == 0.0) continue;  // a fixed DOF keeps its position and velocity exactly
    const double v1 = v_[d] + dv_[d];
    X_[q(d) + w] = v1;
    X_[q(d)] += h * v1 + (m.constrained ? m.positionChange[d] : 0.0);
  }
  system.setState(X_);
}

void BaraffWitkin::assemble(double h) {
  // A = M - h dF/dv - h^2 dF/dq (one structure for all three), b = h (F0 + h dF/dq v0).
  // A has the Jacobians' block structure, so it is one pass over their values.
  Matrices& m = *matrices_;
  const double* kq = m.dFdq.values().data();
  const double* kv = m.dFdv.values().data();
  const auto a = m.A.values();
  const double h2 = h * h;
  parallelFor(a.size(), kGrain, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k)
      a[k] = -h * kv[k] - h2 * kq[k];
  });
  for (std::size_t k = 0; k < m.haloA.size(); ++k)  // off the diagonal: no mass
    m.haloA[k] = -h * m.haloDFdv[k] - h2 * m.haloDFdq[k];
  const std::size_t w = m.A.blockWidth(), dofs = mass_.size();
  for (std::size_t d = 0; d < dofs; ++d)
    m.A.block(m.A.diagonalBlock(d / w))[(d % w) * (w + 1)] += mass_[d];
  m.multiplyDFdq(v_, kv_);
  for (std::size_t d = 0; d < dofs; ++d)
    b_[d] = h * (force_[d] + h * kv_[d]);
  if (m.constrained) {
    for (std::size_t d = 0; d < dofs; ++d)
      b_[d] += h * m.force[d];
    // With dv = z + S y and q1 = q0 + h v1 + y_pos (section 6): the forces see the position
    // change, b += h dF/dq y_pos, and the unknown is the rest of dv, b -= A z (A unfiltered).
    // (Decided alike on every process: a split system's products exchange values.)
    const auto nonZero = [](const std::vector<double>& v) {
      return !globalAll(std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; }));
    };
    if (nonZero(m.positionChange)) {
      m.multiplyDFdq(m.positionChange, kv_);
      for (std::size_t d = 0; d < dofs; ++d)
        b_[d] += h * kv_[d];
    }
    std::copy(b_.begin(), b_.end(), m.fullRhs.begin());
    if (nonZero(m.velocityChange)) {
      m.multiplyA(m.velocityChange, kv_);
      for (std::size_t d = 0; d < dofs; ++d)
        b_[d] -= kv_[d];
    }
  }
  if (!m.filter.allIdentity()) filterMatrix();
  if (m.split != nullptr) filterHalo();
  m.preconditioner.factor(m.A, m.filter,
                          options_.preconditioner == BaraffWitkinPreconditioner::diagonal);
}

void BaraffWitkin::filterMatrix() {
  // A becomes S A S + (I - S): the constrained directions of a block (a fixed DOF, the normal
  // of a contact) get the identity and decouple from the free ones, and with a filtered
  // right-hand side they stay at dv = 0 (z is added after the solve). The filtered PCG
  // multiplies by S anyway; the sweeps of the Gauss–Seidel preconditioner need the filtered
  // matrix itself. S_b A_bj S_j keeps an upper matrix symmetric (each S_b is).
  BlockSparseMatrix& A = matrices_->A;
  const detail::BlockFilter& S = matrices_->filter;
  const std::size_t w = A.blockWidth();
  constexpr std::size_t kMax = 16;
  const auto columns = A.blockColumns();
  for (std::size_t b = 0; b < A.blockRows(); ++b) {
    for (std::size_t k = A.rowBegin(b); k < A.rowEnd(b); ++k) {
      const std::size_t j = columns[k];
      const auto kb = S.kind(b), kj = S.kind(j);
      if (kb == detail::BlockFilter::identity && kj == detail::BlockFilter::identity) continue;
      double* block = A.block(k);
      if (kb == detail::BlockFilter::zero || kj == detail::BlockFilter::zero) {
        std::fill(block, block + w * w, 0.0);
      } else {
        double T[kMax * kMax];
        if (kj == detail::BlockFilter::general) {  // T = B S_j
          multiplyBlocks(block, S.block(j), T, w);
        } else {
          std::copy(block, block + w * w, T);
        }
        if (kb == detail::BlockFilter::general) {  // B = S_b T
          multiplyBlocks(S.block(b), T, block, w);
        } else {
          std::copy(T, T + w * w, block);
        }
      }
      if (j == b) {  // + (I - S_b), and exactly symmetric
        const double* Sb = S.block(b);
        for (std::size_t r = 0; r < w; ++r) {
          for (std::size_t c = 0; c < w; ++c)
            block[r * w + c] += (r == c ? 1.0 : 0.0) - Sb[r * w + c];
        }
        for (std::size_t r = 0; r < w; ++r) {
          for (std::size_t c = 0; c < r; ++c)
            block[r * w + c] = block[c * w + r] = 0.5 * (block[r * w + c] + block[c * w + r]);
        }
      }
    }
  }
}

void BaraffWitkin::filterHalo() {
  // The coupling blocks as filterMatrix() filters A: C becomes S_b C S_h, with the halo
  // blocks' filters from their owners (their rows on the owner's process get S_h C^T S_b).
  Matrices& m = *matrices_;
  const std::size_t w = m.A.blockWidth();
  const auto S = m.filter.values();
  m.split->exchangeHalo(S, m.haloFilter, w * w);
  constexpr std::size_t kMax = 16;
  double T[kMax * kMax];
  for (std::size_t k = 0; k < m.halo.size(); ++k) {
    double* C = m.haloA.data() + k * w * w;
    multiplyBlocks(C, m.haloFilter.data() + m.halo[k][1] * w * w, T, w);
    multiplyBlocks(S.data() + m.halo[k][0] * w * w, T, C, w);
  }
}

namespace {

// Preconditioned conjugate gradients on an operator given as `product(c, q)` (q = A c) and a
// preconditioner `precondition(r, z)` (z = P^-1 r, returning r^T z), started with the initial
// residual in r; x is updated in place. Stops when r^T P^-1 r <= stop, after maxIterations,
// or at a direction of non-positive curvature (counted in limitHits). Returns the iterations.
template <class Product, class Precondition>
int conjugateGradients(const Product& product, const Precondition& precondition,
                       std::vector<double>& x, std::vector<double>& r, std::vector<double>& c,
                       std::vector<double>& q, std::vector<double>& z, double stop,
                       int maxIterations, std::uint64_t& limitHits, double& finalDelta) {
  const std::size_t n = x.size();
  double delta = precondition(r, z);
  c = z;
  int iterations = 0;
  while (delta > stop) {
    if (iterations == maxIterations) {
      ++limitHits;
      break;
    }
    ++iterations;
    const double cq = product(c, q);
    if (!(cq > 0)) {  // not positive definite along c: keep the iterate so far
      ++limitHits;
      break;
    }
    const double alpha = delta / cq;
    parallelFor(n, kGrain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t d = begin; d < end; ++d) {
        x[d] += alpha * c[d];
        r[d] -= alpha * q[d];
      }
    });
    const double previous = delta;
    delta = precondition(r, z);
    const double beta = delta / previous;
    parallelFor(n, kGrain, [&](std::size_t begin, std::size_t end) {
      for (std::size_t d = begin; d < end; ++d)
        c[d] = z[d] + beta * c[d];
    });
  }
  finalDelta = delta;
  return iterations;
}

double dot(const std::vector<double>& x, const std::vector<double>& y) {
  return dotProduct(x, y);  // in fixed chunks: the same for every thread count
}

}  // namespace

int BaraffWitkin::maxIterations() const {
  return options_.cgMaxIterations > 0 ? options_.cgMaxIterations
                                      : static_cast<int>(std::max(globalCount(b_.size()), 10.0));
}

BaraffWitkin::Solved BaraffWitkin::solve(double tolerance) {
  // Baraff & Witkin 1998, section 5.3, with z = 0 (fixed DOFs keep their velocity), started
  // from dv_ (filtered) and preconditioned by P (see BaraffWitkinPreconditioner). A is the
  // filtered matrix S A S + (I - S) (filterMatrix) and b is filtered here, so the iterates stay
  // zero on fixed DOFs without the filter products of the paper's loop.
  const std::size_t dofs = b_.size();
  Matrices& m = *matrices_;
  m.filter.apply(b_, s_);
  // (S b)^T P^-1 (S b); P of a split system holds each process's own blocks.
  const double delta0 = globalSum(m.preconditioner.apply(m.filter, s_, c_));
  m.multiplyA(dv_, q_);
  for (std::size_t d = 0; d < dofs; ++d)
    r_[d] = s_[d] - q_[d];
  const auto product = [&](const std::vector<double>& c, std::vector<double>& q) {
    m.multiplyA(c, q);
    return dot(c, q);
  };
  const auto precondition = [&](const std::vector<double>& r, std::vector<double>& z) {
    return globalSum(m.preconditioner.apply(m.filter, r, z));
  };
  const double stop = tolerance * tolerance * delta0;
  double finalDelta = 0;
  const int iterations = conjugateGradients(product, precondition, dv_, r_, c_, q_, s_, stop,
                                            maxIterations(), limitHits_, finalDelta);
  return {iterations, finalDelta <= options_.cgTolerance * options_.cgTolerance * delta0};
}

BaraffWitkin::Solved BaraffWitkin::solveEisenstat(double tolerance) {
  // PCG with P = T_L D^-1 T_U (T_L = D + L, T_U = D + L^T = T_L^T) is plain PCG, with D as
  // its preconditioner, on the transformed system (Eisenstat, SIAM J. Sci. Stat. Comput. 2,
  // 1981): A~ y = b~, A~ = T_L^-1 A T_U^-1, b~ = T_L^-1 b, dv = T_U^-1 y. Because
  // A = T_L + T_U - D, a product A~ c = t + T_L^-1 (c - D t) with t = T_U^-1 c takes one
  // backward and one forward sweep. The residual r~ = T_L^-1 r has r~^T D r~ = r^T P^-1 r,
  // so the stopping test is the one of solve(). A is already filtered (filterMatrix).
  //   A split system's sweeps run over each process's own blocks (P is block diagonal over
  // the processes), and A has the coupling C to the halo besides: A = T_L + T_U - D + C, so
  // A~ c = t + T_L^-1 (c - D t + C t), one exchange of t per product.
  const std::size_t dofs = b_.size();
  Matrices& m = *matrices_;
  const BlockSparseMatrix& A = m.A;
  const detail::BlockJacobi& D = m.preconditioner;
  // b~ (in kv_) and its size in the D norm.
  m.filter.apply(b_, kv_);
  detail::solveLower(A, D, kv_, kv_);
  const double delta0 = globalSum(detail::multiplyDiagonal(A, kv_, s_));
  // The start: y = T_U dv0, r~ = T_L^-1 (S b - A dv0).
  detail::multiplyUpperTriangle(A, dv_, y_);
  m.multiplyA(dv_, q_);
  m.filter.apply(b_, r_);
  for (std::size_t d = 0; d < dofs; ++d)
    r_[d] -= q_[d];
  detail::solveLower(A, D, r_, r_);
  const auto product = [&](const std::vector<double>& c, std::vector<double>& q) {
    detail::solveUpper(A, D, c, t_, q);  // t = T_U^-1 c, q = c - D t
    m.addHaloProduct(m.haloA, t_, q);    // + C t
    detail::solveLower(A, D, q, q);
    double cq = 0;
    for (std::size_t d = 0; d < dofs; ++d) {
      q[d] += t_[d];
      cq += c[d] * q[d];
    }
    return globalSum(cq);
  };
  const auto precondition = [&](const std::vector<double>& r, std::vector<double>& z) {
    return globalSum(detail::multiplyDiagonal(A, r, z));
  };
  const double stop = tolerance * tolerance * delta0;
  double finalDelta = 0;
  const int iterations = conjugateGradients(product, precondition, y_, r_, c_, q_, s_, stop,
                                            maxIterations(), limitHits_, finalDelta);
  detail::solveUpper(A, D, y_, dv_);
  return {iterations, finalDelta <= options_.cgTolerance * options_.cgTolerance * delta0};
}

namespace detail {

constexpr std::array<Choice<BaraffWitkinPreconditioner>, 3> kPreconditioners = {
    {{"diagonal", BaraffWitkinPreconditioner::diagonal},
     {"block_diagonal", BaraffWitkinPreconditioner::blockDiagonal},
     {"symmetric_gauss_seidel", BaraffWitkinPreconditioner::symmetricGaussSeidel}}};

void addBaraffWitkinSteppers(std::vector<StepperEntry>& registry) {
  const BaraffWitkinOptions d;
  std::vector<MethodOptionSpec> specs = {
      {"cg_tolerance", formatNumber(d.cgTolerance),
       "CG stops when the residual, in the preconditioner's norm, is this fraction of the "
       "right-hand side's; > 0"},
      {"cg_trial_tolerance", formatNumber(d.cgTrialTolerance),
       "with contacts, CG's tolerance for a pass that only finds the contacts (the last is "
       "solved on to cg_tolerance); >= 0, at most cg_tolerance: every pass to cg_tolerance"},
      {"cg_iterations", std::to_string(d.cgMaxIterations),
       "CG iteration cap per step (0: the number of degrees of freedom, at least 10)"},
      {"preconditioner", choiceName(d.preconditioner, kPreconditioners),
       "CG preconditioner: " + choiceList(kPreconditioners)},
      {"warm_start", d.warmStart ? "true" : "false",
       "start CG from the previous step's velocity change: true or false"},
  };
  registry.push_back(
      {{"baraff_witkin", 1,
        "Baraff-Witkin linearised backward Euler on velocities, filtered PCG, order 1, "
        "mechanical systems (cloth at frame-sized steps); forces without a Jacobian explicit",
        false, "mechanical system", std::move(specs)},
       [](const MethodOptions& given) {
         const OptionReader r("baraff_witkin", given);
         BaraffWitkinOptions o;
         o.cgTolerance = r.number("cg_tolerance", o.cgTolerance, 0, false);
         o.cgTrialTolerance = r.number("cg_trial_tolerance", o.cgTrialTolerance, 0, true);
         o.cgMaxIterations = r.whole("cg_iterations", o.cgMaxIterations, 0);
         o.preconditioner = r.choice("preconditioner", o.preconditioner, kPreconditioners);
         o.warmStart = r.boolean("warm_start", o.warmStart);
         return std::make_unique<BaraffWitkin>(o);
       }});
}

}  // namespace detail
}  // namespace phase
