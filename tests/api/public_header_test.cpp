// phase/phase.hpp is the whole public API: it includes every header under include/phase,
// checked against the source tree so that a new public header left out of it fails here, and
// they all compile together in this file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "phase/phase.hpp"

namespace phase {
namespace {

TEST(PublicHeaders, PhaseHppIncludesEveryPublicHeader) {
  namespace fs = std::filesystem;
  const fs::path include = fs::path(PHASE_REFERENCE_DIR) / ".." / ".." / "include";
  ASSERT_TRUE(fs::is_directory(include / "phase")) << include;
  std::ifstream in(include / "phase" / "phase.hpp");
  ASSERT_TRUE(in) << "cannot open phase.hpp under " << include;
  std::stringstream text;
  text << in.rdbuf();
  int headers = 0;
  for (const auto& entry : fs::recursive_directory_iterator(include / "phase")) {
    if (!entry.is_regular_file() || entry.path().extension() != ".hpp") continue;
    const std::string name = fs::relative(entry.path(), include).generic_string();
    if (name == "phase/phase.hpp") continue;
    // phase::mpi is optional (built where MPI is found) and not part of phase::phase.
    if (name.starts_with("phase/mpi/")) continue;
    ++headers;
    EXPECT_NE(text.str().find("#include \"" + name + "\""), std::string::npos)
        << name << " is not included by phase/phase.hpp";
  }
  EXPECT_GT(headers, 0);
}

}  // namespace
}  // namespace phase
