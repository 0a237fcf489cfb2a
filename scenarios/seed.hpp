// Session seeds as users write them: decimal or 0x-hex 64-bit integers.
#pragma once

#include <cstdint>
#include <string_view>

#include "physics/expected.hpp"

namespace hysim::scenarios {

//! Parses "12345" or "0x3039"; the error names the text and the allowed range.
Expected<std::uint64_t> parse_seed(std::string_view text);

//! A fresh seed for a new random session (from the OS entropy source, not the clock alone).
std::uint64_t draw_seed();

}  // namespace hysim::scenarios
