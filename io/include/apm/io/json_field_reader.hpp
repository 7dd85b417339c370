#pragma once
// io's config readers read with the one strict JSON reader (apm/json/field_reader.hpp): every
// error is an apm::json::JsonError (a std::invalid_argument) naming "<context>.<field>".
#include "apm/json/field_reader.hpp"
#include "apm/json/json_error.hpp"
#include "apm/json/parse.hpp"

namespace apm::io {

using apm::json::EnumName;
using apm::json::enumName;
using apm::json::FieldReader;
using apm::json::JsonError;

}  // namespace apm::io
