// Session seeds as users write them: decimal or 0x-hex 64-bit integers.
#pragma once

#include <cstdint>
#include <string_view>

#include "base/expected.hpp"

namespace hysim::scenarios {

//! How seeds may be written, everywhere (flags, case files, recordings' users).
inline constexpr std::string_view kSeedRange = "0 to 18446744073709551615, or 0x hex";
//! Parses "12345" or "0x3039"; the error is base::number_message's, naming `name` (the flag or key).
Expected<std::uint64_t> parse_seed(std::string_view text, std::string_view name = "seed");

//! A fresh seed for a new random session (from the OS entropy source, not the clock alone).
std::uint64_t draw_seed();

}  // namespace hysim::scenarios
