#include "apm/robot/reachability_io.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace apm::robot {
namespace {

constexpr char kMagic[8] = {'A', 'P', 'M', 'R', 'E', 'A', 'C', 'H'};

std::uint64_t fnv1a(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <typename T>
  void putArray(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const char*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  std::vector<char>& bytes() { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size) : data_(data), size_(size) {}
  template <typename T>
  bool get(T& v) {
    if (size_ - pos_ < sizeof(T)) return false;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  template <typename T>
  bool getArray(std::vector<T>& v, std::uint64_t count) {
    if (count > (size_ - pos_) / sizeof(T)) return false;
    v.resize(static_cast<std::size_t>(count));
    // An empty vector's data() may be null, and memcpy from or to null is undefined even for 0
    // bytes (UBSan reports it).
    if (count != 0) std::memcpy(v.data(), data_ + pos_, static_cast<std::size_t>(count) * sizeof(T));
    pos_ += static_cast<std::size_t>(count) * sizeof(T);
    return true;
  }
  [[nodiscard]] std::size_t remaining() const { return size_ - pos_; }

 private:
  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

void putSpec(Writer& w, const ReachabilityGridSpec& s) {
  w.put(s.position_resolution_m);
  for (int a = 0; a < 3; ++a) w.put(s.min_m[a]);
  for (int b : s.position_bins) w.put(static_cast<std::int32_t>(b));
  for (int b : s.angle_bins) w.put(static_cast<std::int32_t>(b));
}

bool getSpec(Reader& r, ReachabilityGridSpec& s) {
  bool ok = r.get(s.position_resolution_m);
  for (int a = 0; a < 3; ++a) ok = ok && r.get(s.min_m[a]);
  for (auto* bins : {&s.position_bins, &s.angle_bins}) {
    for (int& b : *bins) {
      std::int32_t v = 0;
      ok = ok && r.get(v);
      b = v;
    }
  }
  return ok;
}

}  // namespace

std::string saveReachabilityMap(const ReachabilityMap& map, const std::string& path) {
  Writer w;
  w.bytes().insert(w.bytes().end(), kMagic, kMagic + sizeof(kMagic));
  w.put(kReachabilityFileVersion);
  w.put(std::uint32_t{2});
  const ReachabilityBuildInfo& info = map.info();
  w.put(info.samples_per_arm[0]);
  w.put(info.samples_per_arm[1]);
  w.put(info.ik_filled_cells);
  w.put(info.build_seconds);
  w.put(info.seed);
  for (Arm arm : kArms) {
    const ArmReachabilityMap& a = map.arm(arm);
    putSpec(w, a.spec());
    w.put(a.manipulabilityScale());
    w.put(static_cast<std::uint64_t>(a.voxelBlocks().size()));
    w.put(static_cast<std::uint64_t>(a.blocks().size()));
    w.put(static_cast<std::uint64_t>(a.cells().size()));
    w.putArray(a.voxelBlocks());
    w.putArray(a.blocks());
    w.putArray(a.cells());
  }
  const std::uint64_t checksum = fnv1a(w.bytes().data(), w.bytes().size());
  w.put(checksum);
  // Write to a temporary name first so a crash never leaves a half-written cache under `path`.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return "cannot open \"" + tmp + "\" for writing";
    out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    if (!out) return "write to \"" + tmp + "\" failed";
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return "cannot rename \"" + tmp + "\" to \"" + path + "\"";
  return {};
}

ReachabilityLoadResult loadReachabilityMap(const std::string& path,
                                           const std::optional<ReachabilityGrids>& expected) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {{}, "reachability map \"" + path + "\": cannot open file"};
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::string bytes(size > 0 ? static_cast<std::size_t>(size) : 0, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    return {{}, "reachability map \"" + path + "\": read failed"};
  return readReachabilityMap(bytes, path, expected);
}

ReachabilityLoadResult readReachabilityMap(std::string_view bytes, const std::string& source,
                                           const std::optional<ReachabilityGrids>& expected) {
  ReachabilityLoadResult result;
  auto fail = [&](const std::string& why) {
    result.error = "reachability map \"" + source + "\": " + why;
    return result;
  };
  if (bytes.size() < sizeof(kMagic) + 8 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    return fail("not a reachability map (bad magic)");
  Reader r(bytes.data() + sizeof(kMagic), bytes.size() - sizeof(kMagic));
  std::uint32_t version = 0, arms = 0;
  r.get(version);
  if (version != kReachabilityFileVersion)
    return fail("file version " + std::to_string(version) + ", this build reads version " +
                std::to_string(kReachabilityFileVersion) + " (rebuild the map)");
  if (bytes.size() < sizeof(kMagic) + 16) return fail("truncated header");
  std::uint64_t stored_checksum = 0;
  std::memcpy(&stored_checksum, bytes.data() + bytes.size() - 8, 8);
  if (fnv1a(bytes.data(), bytes.size() - 8) != stored_checksum)
    return fail("checksum mismatch (file truncated or corrupted)");
  if (!r.get(arms) || arms != 2) return fail("expected 2 arms");
  ReachabilityBuildInfo info;
  if (!r.get(info.samples_per_arm[0]) || !r.get(info.samples_per_arm[1]) || !r.get(info.ik_filled_cells) || !r.get(info.build_seconds) ||
      !r.get(info.seed))
    return fail("truncated header");
  std::array<ArmReachabilityMap, 2> maps;
  for (Arm arm : kArms) {
    ReachabilityGridSpec spec;
    double scale = 0.0;
    std::uint64_t n_voxels = 0, n_blocks = 0, n_cells = 0;
    if (!getSpec(r, spec) || !r.get(scale) || !r.get(n_voxels) || !r.get(n_blocks) ||
        !r.get(n_cells))
      return fail("truncated arm header");
    if (std::string err = spec.validate(); !err.empty()) return fail(std::string("bad grid: ") + err);
    if (expected && !(spec == (arm == Arm::Left ? expected->left : expected->right)))
      return fail(std::string("grid (resolution or ranges) of the ") + armName(arm) +
                  " arm differs from this build's; rebuild the map");
    std::vector<std::int32_t> voxels;
    std::vector<ArmReachabilityMap::Block> blocks;
    std::vector<ReachabilityCell> cells;
    if (!r.getArray(voxels, n_voxels) || !r.getArray(blocks, n_blocks) || !r.getArray(cells, n_cells))
      return fail("truncated arrays");
    ArmReachabilityMap m(spec, scale, std::move(voxels), std::move(blocks), std::move(cells));
    if (std::string err = m.validate(); !err.empty())
      return fail(std::string(armName(arm)) + " arm: " + err);
    maps[static_cast<std::size_t>(arm)] = std::move(m);
  }
  if (r.remaining() != 8) return fail("unexpected bytes after the arrays");
  result.map = ReachabilityMap(std::move(maps[0]), std::move(maps[1]), info);
  return result;
}

}  // namespace apm::robot
