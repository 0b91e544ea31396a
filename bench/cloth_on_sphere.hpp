#pragma once
// The cloth benches' scene, without its [simulation] table: a 1 m square cloth of n x n
// particles (0.5 kg in all; structural, shear and flex springs), lying flat 1 m up, dropped on
// a ball of radius 0.3 m resting on the ground, with light air drag and friction on the ball.
#include <fmt/format.h>

#include <string>

/// `clothKeys`: more lines for the [[cloth]] table (for example "max_stretch = 1e9").
inline std::string clothOnSphereToml(int n, const std::string& clothKeys = "") {
  return fmt::format(R"(
[[cloth]]
columns = {0}
rows = {0}
width = 1.0
height = 1.0
mass = {1}
origin = [-0.5, 1.0, -0.5]
orientation = "horizontal"
{2}
structural = {{ stiffness = 500, damping = 0.1 }}
shear = {{ stiffness = 100, damping = 0.05 }}
flex = {{ stiffness = 20, damping = 0.01 }}

[drag]
coefficient = 0.001

[[collider]]
type = "sphere"
center = [0, 0.3, 0]
radius = 0.3
friction = 0.3
)",
                     n, 0.5 / (n * n), clothKeys);
}
