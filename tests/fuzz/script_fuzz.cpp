// libFuzzer target: any bytes as a device script (`--input mock:SCRIPT`, `devices --script`).
// The parser must never crash or hang: a script, or one located error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "haptics/scripted_device.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)hysim::haptics::parse_device_script(std::string(reinterpret_cast<const char*>(data), size), "fuzz.script");
  return 0;
}
