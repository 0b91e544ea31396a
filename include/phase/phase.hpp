#pragma once
/// \file
/// The whole public API of phase: every header under include/phase
/// (tests/ode/public_header_test.cpp checks that none is missing).

// The solver side: knows only X, t and f.
#include "phase/ode/algebra.hpp"
#include "phase/ode/baraff_witkin.hpp"
#include "phase/ode/block_sparse_matrix.hpp"
#include "phase/ode/controller.hpp"
#include "phase/ode/error_controlled.hpp"
#include "phase/ode/explicit_rk.hpp"
#include "phase/ode/hermite.hpp"
#include "phase/ode/implicit.hpp"
#include "phase/ode/integrate.hpp"
#include "phase/ode/jacobian.hpp"
#include "phase/ode/linear_solver.hpp"
#include "phase/ode/ode_system.hpp"
#include "phase/ode/rosenbrock.hpp"
#include "phase/ode/second_order_system.hpp"
#include "phase/ode/stepper.hpp"
#include "phase/ode/symplectic.hpp"
#include "phase/ode/tableau.hpp"

// The particle side: knows nothing of solvers.
#include "phase/particles/collider.hpp"
#include "phase/particles/colliders/plane_collider.hpp"
#include "phase/particles/colliders/sphere_collider.hpp"
#include "phase/particles/curl_noise.hpp"
#include "phase/particles/emitter.hpp"
#include "phase/particles/force.hpp"
#include "phase/particles/force_jacobian.hpp"
#include "phase/particles/forces/aerodynamics.hpp"
#include "phase/particles/forces/anchor_spring.hpp"
#include "phase/particles/forces/gravity.hpp"
#include "phase/particles/forces/springs.hpp"
#include "phase/particles/forces/turbulence.hpp"
#include "phase/particles/forces/viscous_drag.hpp"
#include "phase/particles/particle_state.hpp"
#include "phase/particles/particle_system.hpp"
#include "phase/particles/physical_system.hpp"
#include "phase/particles/systems/circle.hpp"
#include "phase/particles/systems/cloth.hpp"
#include "phase/particles/systems/pendulum.hpp"
#include "phase/particles/systems/string.hpp"
#include "phase/particles/wind_field.hpp"

// Scenes: files and built-in systems -> particle systems, and running them.
#include "phase/scene/builtin_scenes.hpp"
#include "phase/scene/load_scene.hpp"
#include "phase/scene/run_scene.hpp"
#include "phase/scene/scene.hpp"
#include "phase/scene/scene_error.hpp"
