// DistributedScene as a MechanicalSystem over its own particles and a SplitMechanicalSystem
// whose halo is its ghosts (the Baraff–Witkin step on a state split among ranks).
#include <mpi.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "phase/mpi/distributed_scene.hpp"

namespace phase::mpi {
namespace {

constexpr int kHaloTag = 18;
constexpr std::uint32_t kNotOwned = std::numeric_limits<std::uint32_t>::max();

}  // namespace

void DistributedScene::massDiagonal(std::span<double> m) const {
  requireSize(m.size(), 3 * owned_.size(), "DistributedScene::massDiagonal");
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::fill_n(m.begin() + 3 * k, 3, local_.mass(owned_[k]));
}

void DistributedScene::constraintFilter(std::span<double> s) const {
  requireSize(s.size(), 3 * owned_.size(), "DistributedScene::constraintFilter");
  for (std::size_t k = 0; k < owned_.size(); ++k)
    std::fill_n(s.begin() + 3 * k, 3, local_.pinned(owned_[k]) ? 0.0 : 1.0);
}

Eigen::SparseMatrix<double> DistributedScene::forceJacobianPattern() const {
  const Eigen::SparseMatrix<double> whole = local_.forceJacobianPattern();
  std::vector<Eigen::Triplet<double>> entries;
  for (int col = 0; col < whole.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(whole, col); it; ++it) {
      const auto r = static_cast<std::size_t>(it.row()), c = static_cast<std::size_t>(it.col());
      const std::uint32_t a = ownedAt_[r / 3], b = ownedAt_[c / 3];
      if (a == kNotOwned || b == kNotOwned) continue;
      entries.emplace_back(static_cast<int>(3 * a + r % 3), static_cast<int>(3 * b + c % 3), 1.0);
    }
  }
  const auto dofs = static_cast<Eigen::Index>(3 * owned_.size());
  Eigen::SparseMatrix<double> pattern(dofs, dofs);
  pattern.setFromTriplets(entries.begin(), entries.end());
  pattern.makeCompressed();
  return pattern;
}

std::vector<std::array<std::uint32_t, 2>> DistributedScene::haloCouplings() const {
  std::vector<std::uint32_t> haloAt(local_.particleCount(), kNotOwned);
  for (std::size_t h = 0; h < haloLocal_.size(); ++h)
    haloAt[haloLocal_[h]] = static_cast<std::uint32_t>(h);
  const Eigen::SparseMatrix<double> whole = local_.forceJacobianPattern();
  std::vector<std::array<std::uint32_t, 2>> pairs;
  for (int col = 0; col < whole.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(whole, col); it; ++it) {
      const std::uint32_t own = ownedAt_[static_cast<std::size_t>(it.row()) / 3];
      const std::uint32_t far = haloAt[static_cast<std::size_t>(it.col()) / 3];
      if (own != kNotOwned && far != kNotOwned) pairs.push_back({own, far});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

void DistributedScene::localJacobians(std::span<const double> X, double t,
                                      ForceJacobianMode mode) const {
  requireSize(X.size(), dimension(), "DistributedScene: the force Jacobians' state");
  if (localDFdq_.blockWidth() != 3 || localDFdq_.blockRows() != local_.particleCount()) {
    // Emitted particles couple to nothing, so the local pattern changes only with the count
    // (and a rank that starts empty builds it too: an empty structure of width 3).
    localDFdq_.build(local_.forceJacobianPattern(), 3, BlockStorage::full);
    localDFdv_ = localDFdq_;
  }
  pullGhosts(X);
  local_.forceJacobianBlocks(x_, t, localDFdq_, localDFdv_, mode);
  jacobianState_ = X.data();
  jacobianTime_ = t;
  jacobianMode_ = mode;
}

void DistributedScene::forceJacobianBlocks(std::span<const double> X, double t,
                                           BlockSparseMatrix& dFdq, BlockSparseMatrix& dFdv,
                                           ForceJacobianMode mode) const {
  localJacobians(X, t, mode);
  if (dFdq.blockRows() != owned_.size() || !dFdv.sameStructure(dFdq))
    throw std::invalid_argument("DistributedScene::forceJacobianBlocks: not the own pattern");
  // Where each stored block of the own matrices is in the local ones, found once per pair of
  // structures.
  if (ownBlockStructure_ != dFdq.structureId() ||
      ownBlockLocalStructure_ != localDFdq_.structureId()) {
    ownBlockSource_.assign(dFdq.storedBlocks(), BlockSparseMatrix::npos);
    const auto columns = dFdq.blockColumns();
    for (std::size_t b = 0; b < dFdq.blockRows(); ++b) {
      for (std::size_t k = dFdq.rowBegin(b); k < dFdq.rowEnd(b); ++k)
        ownBlockSource_[k] = localDFdq_.find(owned_[b], owned_[columns[k]]);
    }
    ownBlockStructure_ = dFdq.structureId();
    ownBlockLocalStructure_ = localDFdq_.structureId();
  }
  for (std::size_t k = 0; k < dFdq.storedBlocks(); ++k) {
    const std::size_t from = ownBlockSource_[k];
    for (auto [to, source] : {std::pair{&dFdq, &localDFdq_}, std::pair{&dFdv, &localDFdv_}}) {
      double* block = to->block(k);
      if (from == BlockSparseMatrix::npos) {
        std::fill_n(block, 9, 0.0);
      } else {
        std::copy_n(source->block(from), 9, block);
      }
    }
  }
}

void DistributedScene::forceJacobians(std::span<const double> X, double t,
                                      Eigen::SparseMatrix<double>& dFdq,
                                      Eigen::SparseMatrix<double>& dFdv,
                                      ForceJacobianMode mode) const {
  localJacobians(X, t, mode);
  for (auto [to, source] : {std::pair{&dFdq, &localDFdq_}, std::pair{&dFdv, &localDFdv_}}) {
    for (int col = 0; col < to->outerSize(); ++col) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(*to, col); it; ++it) {
        const auto r = static_cast<std::size_t>(it.row()), c = static_cast<std::size_t>(it.col());
        const std::size_t k = source->find(owned_[r / 3], owned_[c / 3]);
        it.valueRef() = k == BlockSparseMatrix::npos ? 0.0 : source->block(k)[3 * (r % 3) + c % 3];
      }
    }
  }
}

void DistributedScene::haloJacobianBlocks(std::span<const double> X, double t,
                                          std::span<double> dFdq, std::span<double> dFdv,
                                          ForceJacobianMode mode) const {
  // The same call on every rank (no test of the values, which a NaN would fail on one rank
  // only and leave the others waiting in the next exchange).
  if (X.data() != jacobianState_ || t != jacobianTime_ || mode != jacobianMode_) {
    throw std::logic_error(
        "DistributedScene::haloJacobianBlocks: call forceJacobianBlocks with the same state first");
  }
  if (haloSourceStructure_ != localDFdq_.structureId()) {  // where each coupling's block is
    const auto pairs = haloCouplings();
    haloSource_.resize(pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k)
      haloSource_[k] = localDFdq_.find(owned_[pairs[k][0]], haloLocal_[pairs[k][1]]);
    haloSourceStructure_ = localDFdq_.structureId();
  }
  requireSize(dFdq.size(), 9 * haloSource_.size(), "DistributedScene::haloJacobianBlocks (dFdq)");
  requireSize(dFdv.size(), 9 * haloSource_.size(), "DistributedScene::haloJacobianBlocks (dFdv)");
  for (std::size_t k = 0; k < haloSource_.size(); ++k) {
    const std::size_t from = haloSource_[k];
    for (auto [to, source] : {std::pair{dFdq, &localDFdq_}, std::pair{dFdv, &localDFdv_}}) {
      if (from == BlockSparseMatrix::npos) {
        std::fill_n(to.begin() + 9 * k, 9, 0.0);
      } else {
        std::copy_n(source->block(from), 9, to.begin() + 9 * k);
      }
    }
  }
}

void DistributedScene::exchangeHalo(std::span<const double> own, std::span<double> halo,
                                    std::size_t perBlock) const {
  requireSize(own.size(), perBlock * owned_.size(), "DistributedScene::exchangeHalo (own)");
  requireSize(halo.size(), perBlock * haloLocal_.size(), "DistributedScene::exchangeHalo (halo)");
  std::size_t sendSize = 0;
  for (const Peer& p : peers_)
    sendSize += perBlock * p.send.size();
  sendBuffer_.resize(sendSize);
  std::vector<MPI_Request>& requests = requests_;
  requests.clear();
  std::size_t so = 0, ro = 0;  // the halo is the peers' receive lists, one after the other
  for (const Peer& p : peers_) {
    if (!p.receive.empty()) {
      requests.emplace_back();
      MPI_Irecv(halo.data() + ro, static_cast<int>(perBlock * p.receive.size()), MPI_DOUBLE, p.rank,
                kHaloTag, MPI_COMM_WORLD, &requests.back());
      ro += perBlock * p.receive.size();
    }
    if (!p.send.empty()) {
      double* out = sendBuffer_.data() + so;
      for (std::size_t k = 0; k < p.send.size(); ++k)
        std::copy_n(own.begin() + static_cast<std::ptrdiff_t>(perBlock * ownedAt_[p.send[k]]),
                    perBlock, out + perBlock * k);
      requests.emplace_back();
      MPI_Isend(out, static_cast<int>(perBlock * p.send.size()), MPI_DOUBLE, p.rank, kHaloTag,
                MPI_COMM_WORLD, &requests.back());
      so += perBlock * p.send.size();
    }
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

void DistributedScene::blockConstraints(std::span<const double> X, std::span<const double> dXdt,
                                        double t, double h, const BlockConstraints& out) const {
  // On the local system, whose ghosts it skips (ParticleSystem::setGhost): the own particles'
  // parts in, the same parts out.
  const std::size_t n = local_.particleCount();
  localFilter_.assign(9 * n, 0.0);
  for (auto* v : {&localChange_, &localPosition_, &localForce_})
    v->assign(3 * n, 0.0);
  f_.assign(6 * n, 0.0);
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    const std::size_t i = owned_[k];
    std::copy_n(X.begin() + 6 * k, 6, x_.begin() + 6 * i);
    std::copy_n(dXdt.begin() + 6 * k, 6, f_.begin() + 6 * i);
    std::copy_n(out.filter.begin() + 9 * k, 9, localFilter_.begin() + 9 * i);
    std::copy_n(out.velocityChange.begin() + 3 * k, 3, localChange_.begin() + 3 * i);
    std::copy_n(out.positionChange.begin() + 3 * k, 3, localPosition_.begin() + 3 * i);
    std::copy_n(out.force.begin() + 3 * k, 3, localForce_.begin() + 3 * i);
  }
  std::span<const double> trial;
  if (!out.trial.empty()) {
    localTrial_.assign(x_.begin(), x_.end());
    for (std::size_t k = 0; k < owned_.size(); ++k)
      std::copy_n(out.trial.begin() + 6 * k, 6, localTrial_.begin() + 6 * owned_[k]);
    trial = localTrial_;
  }
  local_.blockConstraints(x_, f_, t, h,
                          {localFilter_, localChange_, localPosition_, localForce_, trial});
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    const std::size_t i = owned_[k];
    std::copy_n(localFilter_.begin() + 9 * i, 9, out.filter.begin() + 9 * k);
    std::copy_n(localChange_.begin() + 3 * i, 3, out.velocityChange.begin() + 3 * k);
    std::copy_n(localPosition_.begin() + 3 * i, 3, out.positionChange.begin() + 3 * k);
    std::copy_n(localForce_.begin() + 3 * i, 3, out.force.begin() + 3 * k);
  }
}

void DistributedScene::constraintImpulses(std::span<const double> X,
                                          std::span<const double> impulse) {
  const std::size_t n = local_.particleCount();
  localImpulse_.assign(3 * n, 0.0);
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    std::copy_n(X.begin() + 6 * k, 6, x_.begin() + 6 * owned_[k]);
    std::copy_n(impulse.begin() + 3 * k, 3, localImpulse_.begin() + 3 * owned_[k]);
  }
  local_.constraintImpulses(x_, localImpulse_);
}

}  // namespace phase::mpi
