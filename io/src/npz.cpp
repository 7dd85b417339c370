#include "apm/io/npz.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>

#include <zlib.h>

namespace apm::io {
namespace {

void put16(std::string& out, std::uint32_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}
void put32(std::string& out, std::uint32_t v) {
  put16(out, v & 0xffff);
  put16(out, v >> 16);
}

// The fields local and central headers share: version, flags, method 0 (stored), time and date
// (1980-01-01 00:00: fixed, so the archive depends only on its contents), crc, sizes, name length.
void putCommon(std::string& out, std::uint32_t crc, std::uint32_t size, const std::string& name) {
  put16(out, 20);  // version needed: 2.0
  put16(out, 0);
  put16(out, 0);
  put16(out, 0);
  put16(out, (0 << 9) | (1 << 5) | 1);
  put32(out, crc);
  put32(out, size);
  put32(out, size);
  put16(out, static_cast<std::uint32_t>(name.size()));
  put16(out, 0);  // extra field length
}

std::uint32_t checked32(std::size_t v, const char* what) {
  if (v > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error(std::string("encodeNpz: ") + what + " over 4 GiB (zip64 not written)");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

std::string encodeNpz(const std::map<std::string, NpyArray>& arrays) {
  std::string out, central;
  for (const auto& [key, array] : arrays) {
    if (key.empty()) throw std::runtime_error("encodeNpz: empty key");
    const std::string name = key + ".npy", member = encodeNpy(array);
    const std::uint32_t size = checked32(member.size(), "member");
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(member.data()), static_cast<uInt>(size)));
    const std::uint32_t offset = checked32(out.size(), "archive");
    put32(out, 0x04034b50);
    putCommon(out, crc, size, name);
    out.append(name).append(member);
    put32(central, 0x02014b50);
    put16(central, 20);  // made by: version 2.0
    putCommon(central, crc, size, name);
    put16(central, 0);  // comment length
    put16(central, 0);  // disk number
    put16(central, 0);  // internal attributes
    put32(central, 0);  // external attributes
    put32(central, offset);
    central.append(name);
  }
  const std::uint32_t central_offset = checked32(out.size(), "archive");
  out.append(central);
  put32(out, 0x06054b50);
  put16(out, 0);
  put16(out, 0);
  put16(out, static_cast<std::uint32_t>(arrays.size()));
  put16(out, static_cast<std::uint32_t>(arrays.size()));
  put32(out, checked32(central.size(), "directory"));
  put32(out, central_offset);
  put16(out, 0);  // comment length
  return out;
}

void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays) {
  writeFileBytes(path, encodeNpz(arrays));
}

}  // namespace apm::io
