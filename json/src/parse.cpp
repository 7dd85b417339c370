#include "apm/json/parse.hpp"

#include <set>
#include <vector>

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

// Sees every event of the parse: counts the nesting and the keys of each open object.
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
        break;
      case Event::key:
        if (!keys_.back().insert(parsed.get<std::string>()).second)
          malformed(context_, "key \"" + parsed.get<std::string>() + "\" given twice");
        break;
      case Event::object_end:
        keys_.pop_back();
        break;
      case Event::array_end:
      case Event::value:
        break;
    }
    return true;
  }

 private:
  const std::string& context_;
  int max_depth_;
  std::vector<std::set<std::string>> keys_;
};

}  // namespace

nlohmann::json parse(std::string_view text, const std::string& context, const ParseLimits& limits) {
  Guard guard(context, limits.max_depth);
  try {
    return json::parse(text.begin(), text.end(),
                       [&guard](int depth, Event event, json& parsed) {
                         return guard(depth, event, parsed);
                       });
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1e400
    malformed(context, withoutTag(e.what()));
  }
}

}  // namespace apm::json
