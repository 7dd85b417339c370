#include "apm/io/vgn_weights.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "apm/io/npy.hpp"

namespace apm::io {
namespace {

static_assert(std::endian::native == std::endian::little, "the weights file is little-endian");

constexpr std::size_t kLengthBytes = 8;

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("VGN weights: " + what); }

std::string shapeText(const std::vector<std::size_t>& shape) { return nlohmann::json(shape).dump(); }

// One tensor's header entry checked against its expected shape; returns its bytes in the data.
std::pair<std::size_t, std::size_t> tensorRange(const nlohmann::json& entry, const std::string& key,
                                                const std::vector<std::size_t>& shape,
                                                std::size_t data_bytes) {
  if (!entry.is_object()) fail(key + ": header entry is not an object");
  if (entry.value("dtype", std::string()) != "F32")
    fail(key + ": dtype " + entry.value("dtype", std::string("(none)")) + ", expected F32");
  const auto s = entry.find("shape");
  if (s == entry.end() || !s->is_array() || s->get<std::vector<std::int64_t>>().size() != shape.size() ||
      s->get<std::vector<std::int64_t>>() != std::vector<std::int64_t>(shape.begin(), shape.end()))
    fail(key + ": shape " + (s == entry.end() ? std::string("(none)") : s->dump()) + ", expected " +
         shapeText(shape));
  const auto o = entry.find("data_offsets");
  if (o == entry.end() || !o->is_array() || o->size() != 2 || !(*o)[0].is_number_unsigned() ||
      !(*o)[1].is_number_unsigned())
    fail(key + ": data_offsets must be [begin, end] in bytes");
  const auto begin = (*o)[0].get<std::uint64_t>(), end = (*o)[1].get<std::uint64_t>();
  std::size_t count = 1;
  for (const std::size_t d : shape) count *= d;
  if (end < begin || end - begin != count * sizeof(float))
    fail(key + ": data_offsets [" + std::to_string(begin) + ", " + std::to_string(end) + ") hold " +
         std::to_string(end >= begin ? end - begin : 0) + " bytes, the shape needs " +
         std::to_string(count * sizeof(float)));
  if (end > data_bytes)
    fail(key + ": truncated: needs data bytes [" + std::to_string(begin) + ", " + std::to_string(end) +
         "), the file has " + std::to_string(data_bytes));
  return {static_cast<std::size_t>(begin), static_cast<std::size_t>(end)};
}

std::vector<float> floatsAt(const char* data, std::pair<std::size_t, std::size_t> range) {
  std::vector<float> v((range.second - range.first) / sizeof(float));
  if (!v.empty()) std::memcpy(v.data(), data + range.first, range.second - range.first);
  return v;
}

nlohmann::json parseHeader(const std::string& bytes, std::size_t& data_start) {
  if (bytes.size() < kLengthBytes) fail("truncated: " + std::to_string(bytes.size()) + " bytes, no header");
  std::uint64_t length = 0;
  std::memcpy(&length, bytes.data(), kLengthBytes);
  if (length > bytes.size() - kLengthBytes)
    fail("truncated: header of " + std::to_string(length) + " bytes, the file has " +
         std::to_string(bytes.size() - kLengthBytes) + " after the length");
  data_start = kLengthBytes + static_cast<std::size_t>(length);
  nlohmann::json header = nlohmann::json::parse(bytes.begin() + kLengthBytes,
                                                bytes.begin() + static_cast<std::ptrdiff_t>(data_start),
                                                nullptr, false);
  if (header.is_discarded() || !header.is_object()) fail("header is not a JSON object");
  return header;
}

}  // namespace

core::VgnWeights decodeVgnWeights(const std::string& bytes) {
  std::size_t data_start = 0;
  const nlohmann::json header = parseHeader(bytes, data_start);
  const std::size_t data_bytes = bytes.size() - data_start;
  const char* data = bytes.data() + data_start;
  std::map<std::string, bool> expected;
  core::VgnWeights weights;
  for (const auto& layer : core::vgnLayers()) {
    const std::string weight_key = std::string(layer.key) + ".weight", bias_key = std::string(layer.key) + ".bias";
    for (const auto& key : {weight_key, bias_key}) {
      expected[key] = true;
      if (!header.contains(key)) fail("missing tensor '" + key + "'");
    }
    core::VgnConvWeights& w = weights.*layer.member;
    w.weight = floatsAt(data, tensorRange(header[weight_key], weight_key, layer.weightShape(), data_bytes));
    w.bias = floatsAt(data, tensorRange(header[bias_key], bias_key,
                                        {static_cast<std::size_t>(layer.out_channels)}, data_bytes));
  }
  for (const auto& [key, value] : header.items())
    if (key != "__metadata__" && !expected.contains(key))
      fail("unexpected tensor '" + key + "' (not in VGN's ConvNet)");
  if (const std::string e = weights.validate(); !e.empty()) fail(e);
  return weights;
}

core::VgnWeights readVgnWeights(const std::string& path) {
  try {
    return decodeVgnWeights(readFileBytes(path));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string encodeVgnWeights(const core::VgnWeights& weights) {
  if (const std::string e = weights.validate(); !e.empty()) fail(e);
  nlohmann::ordered_json header;
  header["__metadata__"] = {{"format", "vgn-convnet"}};
  std::string data;
  const auto add = [&](const std::string& key, const std::vector<std::size_t>& shape, const std::vector<float>& v) {
    const std::size_t begin = data.size();
    data.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
    header[key] = {{"dtype", "F32"}, {"shape", shape}, {"data_offsets", {begin, data.size()}}};
  };
  for (const auto& layer : core::vgnLayers()) {
    const core::VgnConvWeights& w = weights.*layer.member;
    add(std::string(layer.key) + ".weight", layer.weightShape(), w.weight);
    add(std::string(layer.key) + ".bias", {static_cast<std::size_t>(layer.out_channels)}, w.bias);
  }
  std::string text = header.dump();
  text.append((kLengthBytes - text.size() % kLengthBytes) % kLengthBytes, ' ');
  const auto length = static_cast<std::uint64_t>(text.size());
  std::string out(kLengthBytes, '\0');
  std::memcpy(out.data(), &length, kLengthBytes);
  return out.append(text).append(data);
}

void writeVgnWeights(const std::string& path, const core::VgnWeights& weights) {
  writeFileBytes(path, encodeVgnWeights(weights));
}

}  // namespace apm::io
