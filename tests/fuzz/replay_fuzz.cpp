// libFuzzer target: any bytes as a recording handed to `hysim replay`, up to the simulation: the
// reader, the replay plan (tick order, state hashes, gaps) and the case text in the header. None
// may crash, hang or over-allocate; each ends in a plan or one error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenarios/case.hpp"
#include "scenarios/recording.hpp"
#include "scenarios/replay_plan.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto recording =
      hysim::scenarios::read_recording_bytes(std::string(reinterpret_cast<const char*>(data), size), "fuzz.rec");
  if (!recording) return 0;
  auto plan = hysim::scenarios::plan_replay(*recording, "fuzz.rec");
  if (!plan) return 0;
  (void)hysim::scenarios::parse_case(recording->header.case_text, recording->header.case_file);
  return 0;
}
