#pragma once
// Text to JSON for outside input (request bodies, config and scene files, stored records). A
// syntax error, a number too large for a double, nesting deeper than the limit or a key given
// twice is a JsonError of kind Malformed whose field is `context`, e.g.
// "scene: invalid JSON: parse error at line 1, column 2: ...". When the error is in a value (a
// number too large for a double, NaN or another word that is no JSON), the field is instead
// that value's path inside the document and the message names both:
// "body: seed: invalid JSON: number overflow parsing '1e400'" (field "seed").
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apm::json {

struct ParseLimits {
  // Arrays and objects nested in one another; a document nested deeper is rejected while it is
  // parsed, so hostile input cannot make anything that walks the tree recurse deeply.
  int max_depth = 64;
};

[[nodiscard]] nlohmann::json parse(std::string_view text, const std::string& context,
                                   const ParseLimits& limits = {});

}  // namespace apm::json
