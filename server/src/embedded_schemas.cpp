#include "embedded_schemas.hpp"

#include <map>
#include <stdexcept>
#include <string>

namespace apm::server {
namespace {

constexpr std::string_view kComponents = "#/components/schemas/";

using TitleByFile = std::map<std::string, std::string, std::less<>>;

// "file.schema.json#/$defs/x" or "#/$defs/x" (the schema's own) -> its place in the components.
std::string componentRef(const std::string& ref, const std::string& own_title, const TitleByFile& titles) {
  const std::size_t hash = ref.find('#');
  const std::string file = ref.substr(0, hash);
  const std::string fragment = hash == std::string::npos ? std::string() : ref.substr(hash + 1);
  std::string title = own_title;
  if (!file.empty()) {
    const auto it = titles.find(file);
    if (it == titles.end()) throw std::logic_error("schema/: a $ref to an unknown file: " + ref);
    title = it->second;
  }
  return std::string(kComponents).append(title).append(fragment);
}

void rewriteRefs(nlohmann::json& node, const std::string& own_title, const TitleByFile& titles) {
  if (node.is_object()) {
    for (auto& [key, value] : node.items()) {
      if (key == "$ref" && value.is_string())
        value = componentRef(value.get<std::string>(), own_title, titles);
      else
        rewriteRefs(value, own_title, titles);
    }
  } else if (node.is_array()) {
    for (auto& item : node) rewriteRefs(item, own_title, titles);
  }
}

}  // namespace

nlohmann::json sharedSchemaComponents() {
  std::map<std::string, nlohmann::json> parsed;
  TitleByFile titles;
  for (const EmbeddedSchema& s : embeddedSchemas()) {
    nlohmann::json schema = nlohmann::json::parse(s.text);
    titles[std::string(s.file)] = schema.at("title").get<std::string>();
    parsed[std::string(s.file)] = std::move(schema);
  }
  nlohmann::json components = nlohmann::json::object();
  for (auto& [file, schema] : parsed) {
    const std::string& title = titles.at(file);
    // Their identity is now their place in the document; a $id would make refs resolve elsewhere.
    schema.erase("$schema");
    schema.erase("$id");
    rewriteRefs(schema, title, titles);
    components[title] = std::move(schema);
  }
  return components;
}

}  // namespace apm::server
