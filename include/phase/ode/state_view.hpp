#pragma once
/// \file
/// An optional refinement of an OdeSystem: direct access to its state, so that a stepper can
/// advance the state where it lies instead of copying it out (getState) and back (setState).
/// Like the other concepts (second_order_system.hpp, jacobian.hpp) a method finds it with
/// dynamic_cast and works without it; the OdeSystem interface stays the contract.

#include <span>

namespace phase {

class StateView {
 public:
  virtual ~StateView() = default;

  /// The current state, dimension() contiguous doubles, valid until the dimension changes. A
  /// stepper may read it and write it in place; after writing it calls stateChanged().
  virtual std::span<double> stateData() = 0;

  /// The state was written through stateData(): whatever the system derives from it is out of
  /// date. Equivalent to setState() with the values now in stateData().
  virtual void stateChanged() = 0;
};

}  // namespace phase
