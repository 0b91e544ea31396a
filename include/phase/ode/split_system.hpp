#pragma once
/// \file
/// A mechanical system whose blocks are split among processes (phase::mpi::DistributedScene,
/// in the manner of a PETSc matrix split by rows): this process advances its own blocks, the
/// system's state, and its forces couple them also to blocks that other processes own and
/// advance, its halo. Methods that solve with the force Jacobians (the Baraff–Witkin step) find
/// this interface with dynamic_cast. Beside the square Jacobians over the own blocks
/// (MechanicalSystem::forceJacobianBlocks), they multiply by the coupling to the halo, whose
/// values come from their owners through exchangeHalo(); with the reductions of reduction.hpp,
/// every process then computes its rows of the whole system's products. The solver side knows
/// nothing of MPI: the implementation lives in phase::mpi.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "phase/ode/second_order_system.hpp"

namespace phase {

class SplitMechanicalSystem {
 public:
  virtual ~SplitMechanicalSystem() = default;

  /// The number of blocks owned elsewhere that this process's forces couple to.
  virtual std::size_t haloBlockCount() const = 0;

  /// The coupled pairs {own block, halo block}, each once, in a fixed order (the order of
  /// haloJacobianBlocks()). Called once per dimension change.
  virtual std::vector<std::array<std::uint32_t, 2>> haloCouplings() const = 0;

  /// Writes dF/dq and dF/dv of the own blocks' forces with respect to the halo blocks'
  /// positions and velocities, at state X (this process's own blocks; the halo's states come
  /// from their owners): for coupling k, the w x w block at k w^2 of dFdq and dFdv, row-major,
  /// its rows the own block's DOFs. Called right after MechanicalSystem::forceJacobianBlocks()
  /// with the same X, t and mode, so that a system may take both from one evaluation.
  virtual void haloJacobianBlocks(std::span<const double> X, double t, std::span<double> dFdq,
                                  std::span<double> dFdv, ForceJacobianMode mode) const = 0;

  /// `own` holds `perBlock` values per own block; writes those of every halo block, as its
  /// owner holds them, into `halo` (perBlock values per halo block). Collective.
  virtual void exchangeHalo(std::span<const double> own, std::span<double> halo,
                            std::size_t perBlock) const = 0;
};

}  // namespace phase
