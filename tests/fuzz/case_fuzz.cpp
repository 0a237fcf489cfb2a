// libFuzzer target: any bytes as a case file. Parsing and validation must never crash, hang or
// leak; a valid case must also resolve (or fail cleanly) for a seed taken from the input.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scenarios/case.hpp"
#include "scenarios/resolve.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto load = hysim::scenarios::parse_case(text, "fuzz.toml");
  if (!load.ok()) {
    (void)hysim::scenarios::format_all(load.diagnostics);
    return 0;
  }
  std::uint64_t seed = 0;
  for (std::size_t i = 0; i < size && i < 8; ++i) seed = (seed << 8) | data[i];
  const auto session = hysim::scenarios::resolve(*load.spec, seed);
  if (session) (void)hysim::scenarios::to_toml(*session);
  return 0;
}
