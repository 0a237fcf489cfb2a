// libFuzzer target: any bytes as a recording. The reader must never crash, hang or over-allocate:
// it yields whole records, then ends (possibly truncated) or reports the damage.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenarios/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto reader =
      hysim::scenarios::RecordingReader::from_bytes(std::string(reinterpret_cast<const char*>(data), size), "fuzz.rec");
  if (!reader) return 0;
  for (std::size_t n = 0; n <= size; ++n) {  // at most one record per input byte
    auto record = reader->next();
    if (!record || !*record) break;
  }
  return 0;
}
