#pragma once
// `phase run --format npz`: the frames in NumPy's .npz format (a zip of .npy arrays, stored
// uncompressed), which numpy.load reads without parsing text:
//   times     (n_frames,)             float64, s
//   energies  (n_frames, 3)           float64, J: kinetic, potential, total (as energy.csv)
//   states    (n_frames, dimension)   float64, the layout of states.csv, when the dimension
//                                     never changes;
//   states    (sum of dimensions,)    float64, all frames one after another, and
//   offsets   (n_frames + 1,)         int64, frame k = states[offsets[k]:offsets[k+1]],
//                                     when it does (smoke's particles are born and die).
// The states stream to a temporary file as the frames come; the archive is assembled under a
// temporary name and renamed on commit(), so a failed run leaves no partial .npz.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "atomic_file.hpp"

namespace phase::cli {

/// CRC-32 (ISO-HDLC, zip's) of `bytes` continued from `crc` (0 to start).
std::uint32_t crc32(std::uint32_t crc, std::span<const unsigned char> bytes);

/// The .npy (version 1.0) header of a C-ordered array of `descr` ("<f8", "<i8") and `shape`,
/// padded with spaces so that the data starts at a multiple of 64 bytes.
std::string npyHeader(const std::string& descr, const std::vector<std::uint64_t>& shape);

class NpzFrames {
 public:
  /// Opens the temporary files beside `path` (throws UsageError if the folder is unwritable).
  explicit NpzFrames(std::filesystem::path path);

  /// One frame: its time, state and energies {kinetic, potential, total}. Throws RunFailure if
  /// the archive would pass the 4 GiB a zip without its 64-bit extension can hold.
  void frame(double t, std::span<const double> X, std::span<const double, 3> energies);
  /// Writes the archive and renames it onto `path`; throws RunFailure on an I/O error.
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<AtomicFile> states_;  // the states' raw doubles; never committed
  std::vector<double> times_, energies_;
  std::vector<std::int64_t> offsets_{0};
  bool varied_ = false;
};

}  // namespace phase::cli
