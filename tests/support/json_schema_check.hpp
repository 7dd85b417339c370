#pragma once
// A JSON Schema checker for the tests: the subset of draft 2020-12 that the files in schema/ use,
// so a field renamed, dropped, retyped or given a new value in C++ fails a test instead of
// silently blanking a panel of the web UI.
//
// Keywords: type (a name or a list; "integer" is a number written without fraction or exponent,
// as C++ writes its integers, so a count turned into a double is caught), properties, required,
// additionalProperties (false or true), items, enum, minimum, oneOf (exactly one must match),
// $ref ("#/json/pointer", "other.schema.json", "other.schema.json#/json/pointer", resolved
// against the schema folder), $defs. $schema, $id, title, description and $comment are notes.
// Any other keyword is a mistake in the schema: std::invalid_argument naming where it is.
//
// Errors name the JSON path of the offending value: "$.decision.kind: 'Wait' is not one of
// [Move, Grasp, Abort]", "$.paths[2].views[0]: missing required 'ig'".
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace apm::test {

class JsonSchemas {
 public:
  // Schema files are read from `folder` when first used.
  explicit JsonSchemas(std::filesystem::path folder);

  // Every way `value` breaks the schema in file `schema_file` (empty when it is valid).
  // Throws std::invalid_argument for an unreadable schema, an unknown keyword or a $ref that
  // leads nowhere.
  [[nodiscard]] std::vector<std::string> errors(const nlohmann::json& value,
                                                const std::string& schema_file);

  // Checks that every part of the file uses only the keywords above and that each $ref
  // resolves; throws std::invalid_argument naming the first that does not.
  void checkSchema(const std::string& schema_file);

 private:
  struct Target {
    const nlohmann::json* schema;
    std::string file;  // the file the schema lives in (its own "#/..." refs resolve there)
  };
  const nlohmann::json& file(const std::string& name);
  Target resolve(const std::string& ref, const std::string& from_file);
  void check(const nlohmann::json& value, const nlohmann::json& schema, const std::string& in_file,
             const std::string& path, std::vector<std::string>& out);
  void checkObject(const nlohmann::json& value, const nlohmann::json& schema,
                   const std::string& in_file, const std::string& path, std::vector<std::string>& out);
  void checkOneOf(const nlohmann::json& value, const nlohmann::json& branches,
                  const std::string& in_file, const std::string& path, std::vector<std::string>& out);
  void walkSchema(const nlohmann::json& schema, const std::string& in_file, const std::string& where);

  std::filesystem::path folder_;
  std::map<std::string, nlohmann::json> files_;
};

// The schema folder of this source tree (APM_SCHEMA_DIR, set by tests/CMakeLists.txt).
[[nodiscard]] JsonSchemas& projectSchemas();

// "" when there are no errors; otherwise the first few, one a line (for a test's message).
[[nodiscard]] std::string joined(const std::vector<std::string>& errors, std::size_t at_most = 8);

}  // namespace apm::test
