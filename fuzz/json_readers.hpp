#pragma once
// The JSON readers fuzz_json_readers runs, each with an example document (what the code writes:
// a default config's toJson, a request body), from which the seed writer makes its corpus. An
// input's first byte is the reader's index here.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::fuzz {

struct JsonReader {
  const char* name;
  void (*read)(const std::string& text);  // throws what the reader throws
  nlohmann::json (*example)();
  bool server_side;  // errors are ApiError (else apm::json::JsonError)
};

[[nodiscard]] const std::vector<JsonReader>& jsonReaders();

}  // namespace apm::fuzz
