#include "apm/io/npz.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>

#include <zlib.h>

namespace apm::io {
namespace {

constexpr std::uint32_t kLocalSig = 0x04034b50, kCentralSig = 0x02014b50, kEndSig = 0x06054b50;
constexpr std::uint16_t kVersion = 20, kDeflate = 8, kStored = 0, kDosDate1980 = 0x21;

void put16(std::string& s, std::uint32_t v) {
  s.push_back(static_cast<char>(v & 0xff));
  s.push_back(static_cast<char>((v >> 8) & 0xff));
}
void put32(std::string& s, std::uint32_t v) {
  put16(s, v & 0xffff);
  put16(s, v >> 16);
}

std::uint32_t crcOf(const std::string& bytes) {
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

// Raw deflate (no zlib header), as zip members hold it.
std::string deflateRaw(const std::string& in) {
  z_stream z{};
  if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("encodeNpz: deflateInit2 failed");
  std::string out(deflateBound(&z, static_cast<uLong>(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("encodeNpz: deflate failed");
  return out;
}

std::string inflateRaw(const std::string& in, std::size_t size, const std::string& name) {
  z_stream z{};
  if (inflateInit2(&z, -15) != Z_OK) throw std::runtime_error("decodeNpz: inflateInit2 failed");
  std::string out(size, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_FINISH);
  const auto produced = z.total_out;
  inflateEnd(&z);
  if (rc != Z_STREAM_END || produced != size)
    throw std::runtime_error("decodeNpz: member '" + name + "' does not inflate to its size");
  return out;
}

// Header fields shared by the local and the central record, from "version needed" on.
void putCommon(std::string& s, std::uint16_t method, std::uint32_t crc, std::size_t packed,
               std::size_t size, const std::string& name) {
  put16(s, kVersion);
  put16(s, 0);  // flags
  put16(s, method);
  put16(s, 0);  // time
  put16(s, kDosDate1980);
  put32(s, crc);
  put32(s, static_cast<std::uint32_t>(packed));
  put32(s, static_cast<std::uint32_t>(size));
  put16(s, static_cast<std::uint32_t>(name.size()));
  put16(s, 0);  // extra field length
}

}  // namespace

std::string encodeNpzMembers(const std::vector<NpzMember>& members, NpzMethod method) {
  std::string archive, central;
  for (const NpzMember& m : members) {
    if (m.bytes.size() > std::numeric_limits<std::uint32_t>::max() / 2 || m.name.size() > 0xffff)
      throw std::runtime_error("encodeNpzMembers: member '" + m.name + "' too large for a zip32 archive");
    const std::string packed = method == NpzMethod::Deflated ? deflateRaw(m.bytes) : m.bytes;
    const std::uint16_t zip_method = method == NpzMethod::Deflated ? kDeflate : kStored;
    const std::uint32_t crc = crcOf(m.bytes), offset = static_cast<std::uint32_t>(archive.size());
    put32(archive, kLocalSig);
    putCommon(archive, zip_method, crc, packed.size(), m.bytes.size(), m.name);
    archive += m.name;
    archive += packed;
    put32(central, kCentralSig);
    put16(central, kVersion);  // made by
    putCommon(central, zip_method, crc, packed.size(), m.bytes.size(), m.name);
    for (int k = 0; k < 4; ++k) put16(central, 0);  // comment, disk, internal attrs, external lo
    put16(central, 0);                              // external attrs hi
    put32(central, offset);
    central += m.name;
  }
  const auto central_offset = static_cast<std::uint32_t>(archive.size());
  archive += central;
  put32(archive, kEndSig);
  put16(archive, 0);
  put16(archive, 0);
  put16(archive, static_cast<std::uint32_t>(members.size()));
  put16(archive, static_cast<std::uint32_t>(members.size()));
  put32(archive, static_cast<std::uint32_t>(central.size()));
  put32(archive, central_offset);
  put16(archive, 0);  // comment length
  return archive;
}

namespace {

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  [[nodiscard]] std::uint32_t u16(std::size_t at) const { return byte(at) | byte(at + 1) << 8; }
  [[nodiscard]] std::uint32_t u32(std::size_t at) const { return u16(at) | u16(at + 2) << 16; }
  [[nodiscard]] std::string bytes(std::size_t at, std::size_t n) const {
    if (at > s_.size() || n > s_.size() - at)
      throw std::runtime_error("decodeNpz: truncated archive");
    return s_.substr(at, n);
  }

 private:
  [[nodiscard]] std::uint32_t byte(std::size_t at) const {
    if (at >= s_.size()) throw std::runtime_error("decodeNpz: truncated archive");
    return static_cast<unsigned char>(s_[at]);
  }
  const std::string& s_;
};

NpzMember readMember(const Reader& r, std::size_t central_at, std::size_t& next) {
  if (r.u32(central_at) != kCentralSig) throw std::runtime_error("decodeNpz: bad central record");
  const std::uint32_t method = r.u16(central_at + 10), crc = r.u32(central_at + 16);
  const std::uint32_t packed = r.u32(central_at + 20), size = r.u32(central_at + 24);
  const std::uint32_t name_len = r.u16(central_at + 28), extra = r.u16(central_at + 30);
  const std::uint32_t comment = r.u16(central_at + 32), local = r.u32(central_at + 42);
  NpzMember m;
  m.name = r.bytes(central_at + 46, name_len);
  next = central_at + 46 + name_len + extra + comment;
  if (r.u32(local) != kLocalSig)
    throw std::runtime_error("decodeNpz: bad local record of '" + m.name + "'");
  const std::size_t data_at = local + 30 + r.u16(local + 26) + r.u16(local + 28);
  const std::string raw = r.bytes(data_at, packed);
  if (method == kStored) m.bytes = raw;
  else if (method == kDeflate) m.bytes = inflateRaw(raw, size, m.name);
  else throw std::runtime_error("decodeNpz: member '" + m.name + "' uses an unsupported method");
  if (m.bytes.size() != size || crcOf(m.bytes) != crc)
    throw std::runtime_error("decodeNpz: member '" + m.name + "' fails its CRC check");
  return m;
}

}  // namespace

std::vector<NpzMember> decodeNpz(const std::string& archive) {
  constexpr std::size_t kEndSize = 22;
  if (archive.size() < kEndSize) throw std::runtime_error("decodeNpz: too short for a zip archive");
  const Reader r(archive);
  const std::size_t end_at = archive.size() - kEndSize;  // our archives carry no comment
  if (r.u32(end_at) != kEndSig) throw std::runtime_error("decodeNpz: no end of central directory");
  const std::uint32_t count = r.u16(end_at + 10);
  std::size_t at = r.u32(end_at + 16);
  std::vector<NpzMember> out;
  for (std::uint32_t i = 0; i < count; ++i) out.push_back(readMember(r, at, at));
  return out;
}

std::string encodeNpz(const std::map<std::string, NpyArray>& arrays, NpzMethod method) {
  std::vector<NpzMember> members;
  for (const auto& [key, array] : arrays) {
    if (key.empty()) throw std::runtime_error("encodeNpz: empty key");
    members.push_back({key + ".npy", encodeNpy(array)});
  }
  return encodeNpzMembers(members, method);
}

void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays,
              NpzMethod method) {
  writeFileBytes(path, encodeNpz(arrays, method));
}

std::map<std::string, NpyArray> decodeNpzArrays(const std::string& archive) {
  static const std::string kSuffix = ".npy";
  std::map<std::string, NpyArray> arrays;
  for (const NpzMember& m : decodeNpz(archive)) {
    if (m.name.size() <= kSuffix.size() || !m.name.ends_with(kSuffix))
      throw std::runtime_error("decodeNpz: member '" + m.name + "' is not an .npy array");
    arrays[m.name.substr(0, m.name.size() - kSuffix.size())] = decodeNpy(m.bytes);
  }
  return arrays;
}

}  // namespace apm::io
