#include "scenarios/seed.hpp"

#include <charconv>
#include <chrono>
#include <random>
#include <string>

#include "pathology/random.hpp"

namespace hysim::scenarios {

Expected<std::uint64_t> parse_seed(std::string_view text) {
  const std::string shown(text);
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    text.remove_prefix(2);
    base = 16;
  }
  std::uint64_t value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, base);
  if (text.empty() || ec != std::errc() || ptr != end)
    return fail("seed '" + shown + "': not an unsigned 64-bit integer (allowed: 0 to 18446744073709551615, or 0x hex)");
  return value;
}

std::uint64_t draw_seed() {
  // random_device may be deterministic on some platforms; mixing in the clock keeps sessions apart.
  std::random_device device;
  std::uint64_t state = (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
                        static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  return pathology::splitmix64(state);
}

}  // namespace hysim::scenarios
