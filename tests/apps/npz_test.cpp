// `phase run --format npz`: the archive opens with numpy.load and holds exactly what states.csv
// and energy.csv say (Debian's python3-numpy reads it back); the format's parts on their own
// (CRC-32, the .npy header); and a failed run leaves no archive.
#include <gtest/gtest.h>

#include <string_view>

#include "export_npz.hpp"
#include "phase_process.hpp"

namespace {

namespace fs = std::filesystem;

class Npz : public phase::testing::ScratchTest {
 protected:
  /// Compares DIR/frames.npz with the CSV files in Python; "offsets" when the dimension varies.
  void checkWithNumpy(const fs::path& folder, const std::string& layout) {
    // The system's Python has Debian's numpy, whatever python3 comes first on PATH.
    std::string python;
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
      if (shell(std::string(candidate) + " -c 'import numpy'").code == 0) {
        python = candidate;
        break;
      }
    }
    ASSERT_FALSE(python.empty()) << "no python3 with numpy: install python3-numpy";
    const auto o = shell(python + " " + PHASE_SOURCE_DIR + "/tests/apps/scripts/check_npz.py " +
                         folder.string() + " " + layout);
    EXPECT_EQ(o.code, 0) << o.out << o.err;
    last_ = o.out;
  }
  std::string last_;
};

TEST_F(Npz, TheStringsFramesReadBackInNumpyAsTheCsvHasThem) {
  const auto o = phase("run string --duration 2 --format npz --out " + dir_.string());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("wrote " + (dir_ / "frames.npz").string()), std::string::npos) << o.out;
  checkWithNumpy(dir_, "rows");
  EXPECT_EQ(last_, "frames 61, dimension 60\n");
  // Four stored members of known size: 128-byte .npy headers and the raw doubles.
  const std::uintmax_t members = (128 + 61 * 8) + (128 + 61 * 3 * 8) + (128 + 61 * 60 * 8);
  const std::uintmax_t names = std::string_view("times.npyenergies.npystates.npy").size();
  EXPECT_EQ(fs::file_size(dir_ / "frames.npz"), members + 2 * names + 3 * (30 + 46) + 22);
}

TEST_F(Npz, SmokeWhoseDimensionChangesIsFlatWithOffsets) {
  const auto o = phase(std::string("run ") + PHASE_SOURCE_DIR +
                       "/scenes/smoke.toml --duration 1.5 --format npz --out " + dir_.string());
  ASSERT_EQ(o.code, 0) << o.err;
  checkWithNumpy(dir_, "offsets");
  EXPECT_EQ(last_.rfind("frames 46, dimension 0 to ", 0), 0u) << last_;
}

TEST_F(Npz, AFailedRunLeavesNoArchive) {
  const auto o = phase(
      "run string --integrator euler --dt 0.02 --duration 20 "
      "--format npz --out " +
      dir_.string());
  EXPECT_EQ(o.code, 1) << o.err;
  EXPECT_FALSE(fs::exists(dir_ / "frames.npz"));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().find("frames.npz"), std::string::npos)
        << entry.path();
}

TEST(NpzFormat, Crc32IsZipsChecksum) {
  const std::string_view text = "123456789";  // the standard check value of CRC-32/ISO-HDLC
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  EXPECT_EQ(phase::cli::crc32(0, {bytes, text.size()}), 0xCBF43926u);
  // Continued over two pieces, the same as over the whole.
  EXPECT_EQ(phase::cli::crc32(phase::cli::crc32(0, {bytes, 4}), {bytes + 4, 5}), 0xCBF43926u);
}

TEST(NpzFormat, HeaderIsNumpysVersionOneWithDataAlignedTo64Bytes) {
  const std::string h = phase::cli::npyHeader("<f8", {61, 60});
  ASSERT_EQ(h.size() % 64, 0u);
  EXPECT_EQ(h.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(h[8]) + 256 * static_cast<unsigned char>(h[9]),
            h.size() - 10);
  EXPECT_EQ(h.substr(10, 61), "{'descr': '<f8', 'fortran_order': False, 'shape': (61, 60), }");
  EXPECT_EQ(h.back(), '\n');
  EXPECT_NE(phase::cli::npyHeader("<i8", {7}).find("'shape': (7,)"), std::string::npos);
}

}  // namespace
