#include "export_npz.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <fstream>

#include "errors.hpp"

namespace phase::cli {
namespace fs = std::filesystem;
namespace {

// The arrays are written in the machine's byte order, which their descriptor names.
constexpr bool kLittle = std::endian::native == std::endian::little;
const std::string kFloat = kLittle ? "<f8" : ">f8";
const std::string kInt = kLittle ? "<i8" : ">i8";

// A zip without its 64-bit extension counts sizes and offsets in 32 bits.
constexpr std::uint64_t kZipLimit = 0xFFFFFFFFull - (1u << 20);

std::array<std::uint32_t, 256> crcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k)
      c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}

std::span<const unsigned char> bytesOf(const std::string& s) {
  return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

template <typename T>
std::string rawBytes(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

/// Zip's integers are little-endian whatever the machine.
void put(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i)
    out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
}

struct Member {
  std::string name;
  std::uint32_t crc = 0;
  std::uint64_t size = 0, offset = 0;
};

/// The fields local and central headers share, from "version needed" to the extra length.
std::string commonFields(const Member& m) {
  std::string s;
  put(s, 20, 2);      // version needed: 2.0
  put(s, 0, 2);       // flags
  put(s, 0, 2);       // stored, no compression
  put(s, 0, 2);       // time 00:00
  put(s, 0x21, 2);    // date 1980-01-01: the same bytes for the same run
  put(s, m.crc, 4);   //
  put(s, m.size, 4);  // compressed size
  put(s, m.size, 4);  // uncompressed size
  put(s, m.name.size(), 2);
  put(s, 0, 2);  // extra field length
  return s;
}

/// Writes a stored zip member by member, then the central directory.
class ZipWriter {
 public:
  explicit ZipWriter(AtomicFile& file) : file_(file) {}

  /// A member whose content is in memory.
  void add(const std::string& name, const std::string& header, const std::string& data) {
    const std::uint32_t crc = crc32(crc32(0, bytesOf(header)), bytesOf(data));
    begin(name, crc, header.size() + data.size());
    write(header);
    write(data);
  }

  /// A member whose data is the file `data`, read twice: for its CRC, then to copy it.
  void add(const std::string& name, const std::string& header, const fs::path& data) {
    std::uint32_t crc = crc32(0, bytesOf(header));
    const std::uint64_t size = fs::file_size(data);
    forEachChunk(data, [&](const std::string& chunk) { crc = crc32(crc, bytesOf(chunk)); });
    begin(name, crc, header.size() + size);
    write(header);
    forEachChunk(data, [&](const std::string& chunk) { write(chunk); });
  }

  void finish() {
    const std::uint64_t start = offset_;
    for (const Member& m : members_) {
      std::string s;
      put(s, 0x02014b50, 4);
      put(s, 20, 2);  // made by: version 2.0
      s += commonFields(m);
      put(s, 0, 2);  // comment length
      put(s, 0, 2);  // disk number
      put(s, 0, 2);  // internal attributes
      put(s, 0, 4);  // external attributes
      put(s, m.offset, 4);
      s += m.name;
      write(s);
    }
    std::string end;
    put(end, 0x06054b50, 4);
    put(end, 0, 2);  // this disk
    put(end, 0, 2);  // the disk where the directory starts
    put(end, members_.size(), 2);
    put(end, members_.size(), 2);
    put(end, offset_ - start, 4);
    put(end, start, 4);
    put(end, 0, 2);  // comment length
    write(end);
  }

 private:
  void begin(const std::string& name, std::uint32_t crc, std::uint64_t size) {
    members_.push_back({name, crc, size, offset_});
    std::string s;
    put(s, 0x04034b50, 4);
    s += commonFields(members_.back());
    s += name;
    write(s);
  }
  void write(const std::string& bytes) {
    file_.write(bytes);
    offset_ += bytes.size();
  }
  template <typename F>
  static void forEachChunk(const fs::path& path, F&& f) {
    std::ifstream in(path, std::ios::binary);
    std::string chunk(1 << 20, '\0');
    while (in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      const auto got = static_cast<std::size_t>(in.gcount());
      if (got == 0) break;
      f(got == chunk.size() ? chunk : chunk.substr(0, got));
    }
    if (in.bad()) throw RunFailure("cannot read back " + path.string());
  }

  AtomicFile& file_;
  std::vector<Member> members_;
  std::uint64_t offset_ = 0;
};

}  // namespace

std::uint32_t crc32(std::uint32_t crc, std::span<const unsigned char> bytes) {
  static const std::array<std::uint32_t, 256> table = crcTable();
  crc = ~crc;
  for (unsigned char b : bytes)
    crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::string npyHeader(const std::string& descr, const std::vector<std::uint64_t>& shape) {
  std::string dims;
  for (std::uint64_t n : shape)
    dims += fmt::format("{}{}", dims.empty() ? "" : ", ", n);
  if (shape.size() == 1) dims += ",";  // (n,) for one dimension, (n, m) for two
  std::string dict =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': ({}), }}", descr, dims);
  // Magic (6), version (2) and length (2), then the dict padded to a multiple of 64 with '\n'.
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string header("\x93NUMPY\x01\x00", 8);
  put(header, dict.size(), 2);
  return header + dict;
}

NpzFrames::NpzFrames(fs::path path) : path_(std::move(path)) {
  fs::path states = path_;
  states += ".states";
  states_ = std::make_unique<AtomicFile>(states);
}

void NpzFrames::frame(double t, std::span<const double> X, std::span<const double, 3> energies) {
  if (!times_.empty() && static_cast<std::int64_t>(X.size()) != offsets_[1]) varied_ = true;
  times_.push_back(t);
  energies_.insert(energies_.end(), energies.begin(), energies.end());
  offsets_.push_back(offsets_.back() + static_cast<std::int64_t>(X.size()));
  const auto bytes = static_cast<std::uint64_t>(offsets_.back()) * sizeof(double) +
                     (times_.size() * 5 + 1) * sizeof(double);
  if (bytes > kZipLimit) {
    throw RunFailure(fmt::format(
        "--format npz: the frames pass 4 GiB at t = {} s, more than this writer's zip holds "
        "(fewer frames with --fps, or a shorter --duration)",
        t));
  }
  states_->write({reinterpret_cast<const char*>(X.data()), X.size() * sizeof(double)});
}

void NpzFrames::commit() {
  states_->flush();
  const auto total = static_cast<std::uint64_t>(offsets_.back());
  std::error_code error;
  if (fs::file_size(states_->temporaryPath(), error) != total * sizeof(double) || error)
    throw RunFailure("could not write '" + path_.string() + "' (disk full?)");
  const auto frames = static_cast<std::uint64_t>(times_.size());
  AtomicFile archive(path_);
  ZipWriter zip(archive);
  zip.add("times.npy", npyHeader(kFloat, {frames}), rawBytes(times_));
  zip.add("energies.npy", npyHeader(kFloat, {frames, 3}), rawBytes(energies_));
  if (varied_ || frames == 0) {
    zip.add("states.npy", npyHeader(kFloat, {total}), states_->temporaryPath());
    zip.add("offsets.npy", npyHeader(kInt, {frames + 1}), rawBytes(offsets_));
  } else {
    zip.add("states.npy", npyHeader(kFloat, {frames, total / frames}), states_->temporaryPath());
  }
  zip.finish();
  archive.commit();
}

}  // namespace phase::cli
