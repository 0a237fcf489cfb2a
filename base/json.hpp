// JSON as hysim writes it (session reports, `--json` outputs, device monitor lines): values of the
// packaged nlohmann-json library with keys kept in the order they were set, written as one compact
// line. Non-finite numbers are written as null; a string that is not valid UTF-8 (a case name
// read from disk) has its bad bytes replaced by U+FFFD instead of failing the whole document.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace hysim::base {

//! A JSON value whose objects keep their keys in insertion order.
using Json = nlohmann::ordered_json;

//! The value as one line of compact JSON text.
std::string json_text(const Json& value);

//! A number as people read it on a device line: rounded to `significant_digits` (1..17), an
//! integer when the rounded value is one (300, not 300.0), -0 written as 0, null if not finite.
Json rounded_number(double value, int significant_digits);

}  // namespace hysim::base
