#include "apm/io/npy.hpp"

#include <bit>
#include <cctype>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace apm::io {

static_assert(std::endian::native == std::endian::little, "npy/ply writers assume a little-endian host");

std::size_t NpyArray::elementCount() const {
  std::size_t n = 1;
  for (const std::size_t s : shape) n *= s;
  return n;
}

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "' for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("error reading '" + path + "'");
  return ss.str();
}

void writeFileBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot open '" + path + "' for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("error writing '" + path + "'");
}

std::string encodeNpy(const NpyArray& array) {
  if (array.elementCount() != array.data.size())
    throw std::runtime_error("encodeNpy: shape holds " + std::to_string(array.elementCount()) +
                             " values but data has " + std::to_string(array.data.size()));
  std::string shape = "(";
  for (std::size_t n = 0; n < array.shape.size(); ++n) {
    shape += std::to_string(array.shape[n]);
    if (array.shape.size() == 1 || n + 1 < array.shape.size()) shape += ", ";
  }
  if (array.shape.size() == 1) shape.pop_back();  // "(40,)"
  shape += ")";
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  // magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header += '\n';
  if (header.size() > std::numeric_limits<std::uint16_t>::max())
    throw std::runtime_error("encodeNpy: header too long");
  std::string out("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  out += static_cast<char>(len & 0xff);
  out += static_cast<char>(len >> 8);
  out += header;
  const std::size_t offset = out.size();
  out.resize(offset + array.data.size() * sizeof(float));
  if (!array.data.empty()) std::memcpy(out.data() + offset, array.data.data(), array.data.size() * sizeof(float));
  return out;
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("npy: " + what); }

// Value text following 'key': in the header dict (up to the next top-level ',' or '}').
std::string dictValue(const std::string& header, const std::string& key) {
  const std::string quoted1 = "'" + key + "'", quoted2 = "\"" + key + "\"";
  std::size_t pos = header.find(quoted1);
  std::size_t klen = quoted1.size();
  if (pos == std::string::npos) {
    pos = header.find(quoted2);
    klen = quoted2.size();
  }
  if (pos == std::string::npos) fail("header has no '" + key + "' entry");
  pos = header.find(':', pos + klen);
  if (pos == std::string::npos) fail("header entry '" + key + "' has no value");
  ++pos;
  int depth = 0;
  std::size_t end = pos;
  for (; end < header.size(); ++end) {
    const char c = header[end];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
    if (depth < 0) fail("header entry '" + key + "' is malformed");
  }
  std::string v = header.substr(pos, end - pos);
  const auto issp = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!v.empty() && issp(static_cast<unsigned char>(v.front()))) v.erase(v.begin());
  while (!v.empty() && issp(static_cast<unsigned char>(v.back()))) v.pop_back();
  return v;
}

}  // namespace

NpyArray decodeNpy(const std::string& bytes) {
  if (bytes.size() < 10 || bytes.compare(0, 6, std::string("\x93NUMPY", 6)) != 0)
    fail("not a .npy file (bad magic)");
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0, header_start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<std::size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) fail("truncated header");
    header_len = 0;
    for (int b = 0; b < 4; ++b)
      header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + static_cast<std::size_t>(b)])) << (8 * b);
    header_start = 12;
  } else {
    fail("unsupported format version " + std::to_string(major));
  }
  if (bytes.size() < header_start + header_len) fail("truncated header");
  const std::string header = bytes.substr(header_start, header_len);
  const std::string descr = dictValue(header, "descr");
  if (descr != "'<f4'" && descr != "\"<f4\"")
    fail("dtype " + descr + " is not supported (need '<f4', little-endian float32)");
  const std::string fortran = dictValue(header, "fortran_order");
  if (fortran != "False") fail("fortran_order " + fortran + " is not supported (need False)");
  const std::string shape_text = dictValue(header, "shape");
  if (shape_text.size() < 2 || shape_text.front() != '(' || shape_text.back() != ')')
    fail("shape '" + shape_text + "' is not a tuple");
  NpyArray out;
  {
    std::string inner = shape_text.substr(1, shape_text.size() - 2);
    std::size_t pos = 0;
    while (pos < inner.size()) {
      while (pos < inner.size() && (std::isspace(static_cast<unsigned char>(inner[pos])) || inner[pos] == ',')) ++pos;
      if (pos >= inner.size()) break;
      std::size_t end = pos;
      while (end < inner.size() && std::isdigit(static_cast<unsigned char>(inner[end]))) ++end;
      if (end == pos || end - pos > 12) fail("shape '" + shape_text + "' has a bad dimension");
      out.shape.push_back(static_cast<std::size_t>(std::stoull(inner.substr(pos, end - pos))));
      pos = end;
    }
  }
  if (out.shape.size() > 8) fail("too many dimensions");
  std::size_t count = 1;
  for (const std::size_t s : out.shape) {
    if (s != 0 && count > (std::numeric_limits<std::size_t>::max() / 8) / s) fail("shape too large");
    count *= s;
  }
  const std::size_t data_start = header_start + header_len;
  const std::size_t have = bytes.size() - data_start;
  if (have != count * sizeof(float))
    fail("data holds " + std::to_string(have) + " bytes but shape " + shape_text + " needs " +
         std::to_string(count * sizeof(float)) + (have < count * sizeof(float) ? " (truncated)" : ""));
  out.data.resize(count);
  if (count > 0) std::memcpy(out.data.data(), bytes.data() + data_start, count * sizeof(float));
  return out;
}

void writeNpy(const std::string& path, const NpyArray& array) { writeFileBytes(path, encodeNpy(array)); }

NpyArray readNpy(const std::string& path) {
  try {
    return decodeNpy(readFileBytes(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace apm::io
