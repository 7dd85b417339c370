#include "json_schema_check.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace apm::test {
namespace {

const std::set<std::string>& notes() {
  static const std::set<std::string> keys{"$schema", "$id", "title", "description", "$comment"};
  return keys;
}

const std::set<std::string>& keywords() {
  static const std::set<std::string> keys{"type",  "properties", "required", "additionalProperties",
                                          "items", "enum",       "minimum",  "oneOf",
                                          "$ref",  "$defs"};
  return keys;
}

const std::set<std::string>& typeNames() {
  static const std::set<std::string> names{"object", "array",   "string", "number",
                                           "integer", "boolean", "null"};
  return names;
}

bool hasType(const nlohmann::json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "number") return v.is_number();
  if (type == "integer") return v.is_number_integer();  // written without fraction or exponent
  if (type == "boolean") return v.is_boolean();
  return v.is_null();
}

std::string typeOf(const nlohmann::json& v) {
  if (v.is_number_integer()) return "integer";
  if (v.is_number_float()) return "number";
  return v.type_name();  // object, array, string, boolean, null
}

// A short rendering of a value for a message.
std::string shown(const nlohmann::json& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57).append("...") : s;
}

std::vector<std::string> typeList(const nlohmann::json& type) {
  std::vector<std::string> out;
  if (type.is_string()) out.push_back(type.get<std::string>());
  if (type.is_array())
    for (const auto& t : type) out.push_back(t.is_string() ? t.get<std::string>() : std::string("?"));
  return out;
}

std::string listed(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s.append(s.empty() ? "" : ", ").append(i);
  return s;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(std::string("schema ").append(where).append(": ").append(what));
}

}  // namespace

JsonSchemas::JsonSchemas(std::filesystem::path folder) : folder_(std::move(folder)) {}

const nlohmann::json& JsonSchemas::file(const std::string& name) {
  const auto it = files_.find(name);
  if (it != files_.end()) return it->second;
  if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    fail(name, "a $ref names a file of the schema folder, no path");
  std::ifstream in(folder_ / name);
  if (!in) fail(name, "cannot open " + (folder_ / name).string());
  std::stringstream text;
  text << in.rdbuf();
  try {
    return files_.emplace(name, nlohmann::json::parse(text.str())).first->second;
  } catch (const nlohmann::json::exception& e) {
    fail(name, std::string("not JSON: ") + e.what());
  }
}

JsonSchemas::Target JsonSchemas::resolve(const std::string& ref, const std::string& from_file) {
  const auto hash = ref.find('#');
  const std::string name = hash == 0 ? from_file : ref.substr(0, hash);
  const std::string pointer = hash == std::string::npos ? std::string() : ref.substr(hash + 1);
  const nlohmann::json& root = file(name);
  if (pointer.empty()) return {&root, name};
  try {
    return {&root.at(nlohmann::json::json_pointer(pointer)), name};
  } catch (const nlohmann::json::exception&) {
    fail(from_file, "$ref '" + ref + "' leads nowhere");
  }
}

std::vector<std::string> JsonSchemas::errors(const nlohmann::json& value, const std::string& schema_file) {
  std::vector<std::string> out;
  check(value, file(schema_file), schema_file, "$", out);
  return out;
}

void JsonSchemas::check(const nlohmann::json& value, const nlohmann::json& schema,
                        const std::string& in_file, const std::string& path,
                        std::vector<std::string>& out) {
  if (!schema.is_object()) fail(in_file + " at " + path, "a schema must be an object");
  for (const auto& item : schema.items())
    if (!keywords().count(item.key()) && !notes().count(item.key()))
      fail(in_file + " at " + path, "unsupported keyword '" + item.key() + "'");
  if (const auto ref = schema.find("$ref"); ref != schema.end()) {
    const Target t = resolve(ref->get<std::string>(), in_file);
    check(value, *t.schema, t.file, path, out);
  }
  if (const auto type = schema.find("type"); type != schema.end()) {
    const std::vector<std::string> types = typeList(*type);
    if (std::none_of(types.begin(), types.end(), [&](const std::string& t) { return hasType(value, t); })) {
      out.push_back(path + ": is " + typeOf(value) + ", expected " + listed(types));
      return;  // the other keywords would only repeat it
    }
  }
  if (const auto e = schema.find("enum"); e != schema.end()) {
    if (std::find(e->begin(), e->end(), value) == e->end()) {
      std::vector<std::string> options;
      for (const auto& o : *e) options.push_back(o.is_string() ? o.get<std::string>() : o.dump());
      out.push_back(path + ": " + shown(value) + " is not one of [" + listed(options) + "]");
    }
  }
  if (const auto m = schema.find("minimum"); m != schema.end() && value.is_number() &&
                                             value.get<double>() < m->get<double>())
    out.push_back(path + ": " + shown(value) + " is below the minimum " + m->dump());
  if (value.is_object()) checkObject(value, schema, in_file, path, out);
  if (const auto items = schema.find("items"); items != schema.end() && value.is_array())
    for (std::size_t i = 0; i < value.size(); ++i)
      check(value[i], *items, in_file, path + "[" + std::to_string(i) + "]", out);
  if (const auto one = schema.find("oneOf"); one != schema.end()) checkOneOf(value, *one, in_file, path, out);
}

void JsonSchemas::checkObject(const nlohmann::json& value, const nlohmann::json& schema,
                              const std::string& in_file, const std::string& path,
                              std::vector<std::string>& out) {
  static const nlohmann::json kNone = nlohmann::json::object();
  const auto p = schema.find("properties");
  const nlohmann::json& properties = p != schema.end() ? *p : kNone;
  if (const auto req = schema.find("required"); req != schema.end())
    for (const auto& key : *req)
      if (!value.contains(key.get<std::string>()))
        out.push_back(path + ": missing required '" + key.get<std::string>() + "'");
  const auto extra = schema.find("additionalProperties");
  const bool closed = extra != schema.end() && extra->is_boolean() && !extra->get<bool>();
  for (const auto& [key, v] : value.items()) {
    const auto sub = properties.find(key);
    if (sub != properties.end())
      check(v, *sub, in_file, path + "." + key, out);
    else if (closed)
      out.push_back(path + "." + key + ": not in the schema (additionalProperties is false)");
  }
}

void JsonSchemas::checkOneOf(const nlohmann::json& value, const nlohmann::json& branches,
                             const std::string& in_file, const std::string& path,
                             std::vector<std::string>& out) {
  std::size_t matched = 0;
  std::vector<std::string> closest;
  bool have_closest = false;
  for (const auto& branch : branches) {
    std::vector<std::string> errs;
    check(value, branch, in_file, path, errs);
    if (errs.empty()) {
      ++matched;
    } else if (!have_closest || errs.size() < closest.size()) {
      closest = std::move(errs);  // the branch it nearly is says best what is wrong
      have_closest = true;
    }
  }
  if (matched == 1) return;
  if (matched == 0) {
    out.push_back(path + ": matches none of the " + std::to_string(branches.size()) +
                  " alternatives (oneOf); the closest fails with:");
    out.insert(out.end(), closest.begin(), closest.end());
  } else {
    out.push_back(path + ": matches " + std::to_string(matched) + " alternatives (oneOf wants one)");
  }
}

void JsonSchemas::checkSchema(const std::string& schema_file) {
  walkSchema(file(schema_file), schema_file, "#");
}

void JsonSchemas::walkSchema(const nlohmann::json& schema, const std::string& in_file,
                             const std::string& where) {
  const std::string at = in_file + " at " + where;
  if (!schema.is_object()) fail(at, "a schema must be an object");
  for (const auto& [key, v] : schema.items()) {
    if (notes().count(key)) continue;
    if (!keywords().count(key)) fail(at, "unsupported keyword '" + key + "'");
    const std::string here = where + "/" + key;
    if (key == "type") {
      const std::vector<std::string> types = typeList(v);
      if (types.empty()) fail(at, "type must be a name or a list of names");
      for (const std::string& t : types)
        if (!typeNames().count(t)) fail(at, "unknown type '" + t + "'");
    } else if (key == "properties" || key == "$defs") {
      if (!v.is_object()) fail(at, key + " must be an object");
      for (const auto& [name, sub] : v.items()) walkSchema(sub, in_file, here + "/" + name);
    } else if (key == "items") {
      walkSchema(v, in_file, here);
    } else if (key == "oneOf") {
      if (!v.is_array() || v.empty()) fail(at, "oneOf must be a non-empty list");
      for (std::size_t i = 0; i < v.size(); ++i) walkSchema(v[i], in_file, here + "/" + std::to_string(i));
    } else if (key == "required" || key == "enum") {
      if (!v.is_array()) fail(at, key + " must be a list");
      if (key == "required")
        for (const auto& r : v)
          if (!r.is_string()) fail(at, "required lists property names");
    } else if (key == "additionalProperties") {
      if (!v.is_boolean()) fail(at, "additionalProperties must be true or false here");
    } else if (key == "minimum") {
      if (!v.is_number()) fail(at, "minimum must be a number");
    } else if (key == "$ref") {
      if (!v.is_string()) fail(at, "$ref must be a string");
      (void)resolve(v.get<std::string>(), in_file);  // throws when it leads nowhere
    }
  }
}

JsonSchemas& projectSchemas() {
  static JsonSchemas schemas{std::filesystem::path(APM_SCHEMA_DIR)};
  return schemas;
}

std::string joined(const std::vector<std::string>& errors, std::size_t at_most) {
  std::string s;
  for (std::size_t i = 0; i < errors.size() && i < at_most; ++i) s.append(errors[i]).append("\n");
  if (errors.size() > at_most) s.append("... and ").append(std::to_string(errors.size() - at_most)).append(" more\n");
  return s;
}

}  // namespace apm::test
