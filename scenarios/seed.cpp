#include "scenarios/seed.hpp"

#include <charconv>
#include <chrono>
#include <random>
#include <string>

#include "base/number.hpp"
#include "base/random.hpp"

namespace hysim::scenarios {

Expected<std::uint64_t> parse_seed(std::string_view text, std::string_view name) {
  const auto r = base::parse_unsigned(text, 0, UINT64_MAX, base::Hex::allowed);
  if (!r) return fail(base::number_message(name, text, r.problem, kSeedRange));
  return r.value;
}

std::uint64_t draw_seed() {
  // random_device may be deterministic on some platforms; mixing in the clock keeps sessions apart.
  std::random_device device;
  std::uint64_t state = (static_cast<std::uint64_t>(device()) << 32) ^ device() ^
                        static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  return base::splitmix64(state);
}

}  // namespace hysim::scenarios
