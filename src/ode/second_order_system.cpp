#include "phase/ode/second_order_system.hpp"

#include <stdexcept>

namespace phase {

void MechanicalSystem::forceJacobianBlocks(std::span<const double>, double, BlockSparseMatrix&,
                                           BlockSparseMatrix&, ForceJacobianMode) const {
  throw std::logic_error(
      "MechanicalSystem::forceJacobianBlocks called on a system that does not offer it "
      "(hasForceJacobianBlocks() is false)");
}

void MechanicalSystem::blockConstraints(std::span<const double>, std::span<const double>, double,
                                        double, const BlockConstraints&) const {
  throw std::logic_error(
      "MechanicalSystem::blockConstraints called on a system that does not offer it "
      "(hasBlockConstraints() is false)");
}

}  // namespace phase
