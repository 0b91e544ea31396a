// Malformed scene files, each with the message and location it must produce. Nothing is built
// from a bad file, and the command line turns these into exit code 2 (tests/apps/cli_test.cpp).
#include <gtest/gtest.h>

#include "phase/scene/load_scene.hpp"

namespace phase {
namespace {

struct Case {
  const char* file;
  std::uint32_t line;
  std::uint32_t column;
  const char* message;  // a part of the message that must appear
};

const Case kCases[] = {
    {"unknown-key.toml", 6, 1, "[[string]] #1 has no key 'stifness'; expected one of: particles"},
    {"unknown-table.toml", 1, 2, "the scene has no table or key 'strng'"},
    {"negative-mass.toml", 3, 8, "[[string]] #1 mass: expected a number > 0, got -0.1"},
    {"wrong-type.toml", 2, 13, "particles: expected a whole number >= 2, got \"ten\""},
    {"pinned-past-end.toml", 4, 17, "pinned: index past the last particle (the cloth has 16"},
    {"missing-type.toml", 1, 1, "[[collider]] #1 is missing the required key 'type'"},
    {"missing-rate.toml", 1, 1, "[[emitter]] #1 is missing the required key 'rate'"},
    {"zero-length.toml", 3, 10, "[[string]] #1 length: expected a number > 0, got 0"},
    {"syntax.toml", 1, 10, "expected ']'"},
    {"negative-dt.toml", 2, 6, "[simulation] dt: expected a number > 0, got -0.01"},
    {"restitution-range.toml", 4, 15, "restitution: expected a number in [0, 1], got 1.5"},
    {"unknown-pin.toml", 2, 7, "pin: expected one of \"none\""},
    {"unknown-collider.toml", 1, 1, "type: expected \"plane\" or \"sphere\", got \"cube\""},
    {"short-vector.toml", 2, 10, "origin: expected an array of 3 numbers"},
    {"no-particles.toml", 0, 0, "the scene has no particles"},
    {"huge-float-count.toml", 4, 11, "columns: expected a whole number >= 2"},
    // [simulation.options]: each value is checked by the integrator it is for, where it stands.
    {"unknown-option.toml", 6, 20,
     "[simulation] options.newton_iteration: integrator 'backward_euler' has no option "
     "'newton_iteration'; its options: "},
    {"negative-newton-tolerance.toml", 5, 20,
     "[simulation] options.newton_tolerance: integrator 'backward_euler', option "
     "newton_tolerance: expected a number > 0, got '-1'"},
    {"unknown-preconditioner.toml", 5, 18,
     "[simulation] options.preconditioner: integrator 'baraff_witkin', option preconditioner: "
     "expected one of diagonal, block_diagonal, symmetric_gauss_seidel, got 'bogus'"},
    {"option-array.toml", 5, 18,
     "[simulation] options.preconditioner: expected a number, text or boolean"},
    {"option-for-another-integrator.toml", 5, 21,
     "[simulation] options.newton_iterations: integrator 'rk4' has no option "
     "'newton_iterations'; its options: none"},
    // [[cloth]] self-collision.
    {"thickness-past-spacing.toml", 5, 13,
     "[[cloth]] #1 thickness: must be below half the particle spacing (0.05 m here), got 0.08"},
    {"negative-thickness.toml", 3, 13, "[[cloth]] #1 thickness: expected a number > 0, got -0.001"},
    {"self-collision-not-boolean.toml", 4, 18, "self_collision: expected true or false"},
};

TEST(SceneErrors, EachMalformedFileNamesFileLineColumnAndProblem) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(PHASE_SCENE_ERRORS_DIR) + "/" + c.file;
    try {
      (void)loadScene(path);
      ADD_FAILURE() << "no error";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_EQ(e.line(), c.line);
      EXPECT_EQ(e.column(), c.column);
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
      const std::string prefix =
          c.line ? path + ":" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": "
                 : path + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
  }
}

TEST(SceneErrors, AMissingFileIsAnError) {
  EXPECT_THROW(loadScene("/no/such/scene.toml"), SceneError);
}

TEST(SceneErrors, ErrorsFromTextNameTheSource) {
  try {
    (void)parseScene("[[string]]\nmass = true\n", "inline.toml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "inline.toml:2:8: [[string]] #1 mass: expected a number > 0, got true");
  }
}

}  // namespace
}  // namespace phase
