#include "apm/json/parse.hpp"

#include <set>
#include <vector>

#include "apm/json/field_reader.hpp"
#include "apm/json/json_error.hpp"

namespace apm::json {
namespace {

using nlohmann::json;
using Event = json::parse_event_t;

// nlohmann's message without its "[json.exception.parse_error.101] " tag.
std::string withoutTag(const char* what) {
  const std::string s = what;
  const std::size_t end = s.find("] ");
  return s.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? s.substr(end + 2) : s;
}

[[noreturn]] void malformed(const std::string& context, const std::string& why) {
  std::string detail = "invalid JSON: ";
  detail.append(why);
  throw JsonError(ErrorKind::Malformed, context, detail);
}

// Sees every event of the parse: counts the nesting, the keys of each open object, and where the
// value being read sits ("scene.seed", "xs[2]"), so an error in a value can name it.
class Guard {
 public:
  Guard(const std::string& context, int max_depth) : context_(context), max_depth_(max_depth) {}

  bool operator()(int depth, Event event, const json& parsed) {
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        // depth counts the containers this one is inside.
        if (depth >= max_depth_)
          malformed(context_, "nested deeper than " + std::to_string(max_depth_) + " levels");
        if (event == Event::object_start) keys_.emplace_back();
        frames_.push_back({event == Event::array_start, {}, false, 0});
        break;
      case Event::key:
        if (!keys_.back().insert(parsed.get<std::string>()).second)
          malformed(context_, "key \"" + parsed.get<std::string>() + "\" given twice");
        frames_.back().key = parsed.get<std::string>();
        frames_.back().has_key = true;
        break;
      case Event::object_end:
      case Event::array_end:
        if (event == Event::object_end) keys_.pop_back();
        frames_.pop_back();
        valueRead();
        break;
      case Event::value:
        valueRead();
        break;
    }
    return true;
  }

  // The path of the value being read, relative to the document; empty outside any value (at the
  // top, or where a key is expected).
  [[nodiscard]] std::string where() const {
    std::string path;
    for (const Frame& f : frames_) {
      if (f.array) {
        path = elementPath(path, f.index);
      } else {
        if (!f.has_key) return {};
        path = fieldPath(path, f.key);
      }
    }
    return path;
  }

 private:
  struct Frame {
    bool array;
    std::string key;    // objects: the last key read
    bool has_key;       // objects: a key read, its value not yet
    std::size_t index;  // arrays: the element being read
  };
  void valueRead() {
    if (frames_.empty()) return;
    if (frames_.back().array)
      ++frames_.back().index;
    else
      frames_.back().has_key = false;
  }

  const std::string& context_;
  int max_depth_;
  std::vector<std::set<std::string>> keys_;
  std::vector<Frame> frames_;
};

// A number too large for a double, or a value that is no JSON (NaN, Infinity, a bare word): the
// value's path is worth naming. Other syntax errors (a missing brace) are about no one field.
bool aboutAValue(const json::exception& e) {
  const std::string what = e.what();
  return e.id == 406 || what.find("while parsing value") != std::string::npos;
}

}  // namespace

nlohmann::json parse(std::string_view text, const std::string& context, const ParseLimits& limits) {
  Guard guard(context, limits.max_depth);
  try {
    return json::parse(text.begin(), text.end(),
                       [&guard](int depth, Event event, json& parsed) {
                         return guard(depth, event, parsed);
                       });
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    const std::string at = aboutAValue(e) ? guard.where() : std::string();
    if (at.empty()) malformed(context, withoutTag(e.what()));
    throw JsonError(ErrorKind::Malformed, at, "invalid JSON: " + withoutTag(e.what())).in(context);
  }
}

}  // namespace apm::json
