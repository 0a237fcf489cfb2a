// Writes a small valid recording (header, ticks with samples and events, hashes, end) to argv[1],
// as the seed corpus of recording_fuzz.
#include <cstdio>
#include <fstream>
#include <vector>

#include "scenarios/recording.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seed_recording OUT\n");
    return 2;
  }
  using namespace hysim::scenarios;
  RecordingHeader header;
  header.build_version = "hysim fuzz seed";
  header.seed = 42;
  header.case_file = "random.toml";
  header.case_text = "format = 1\n";
  header.roles = {"scope", "instrument"};
  std::vector<std::byte> out;
  encode_prologue_and_header(header, out);
  for (std::uint64_t t = 1; t <= 4; ++t) {
    TickRecord tick;
    tick.tick = t;
    tick.sample_count = 2;
    tick.roles = {0, 1, 0, 0};
    tick.samples[0].position_m = {0.001 * static_cast<double>(t), 0.0, 0.0};
    tick.event_count = 1;
    tick.events[0] = {1, static_cast<std::uint32_t>(t), 0.5};
    encode_record(tick, out);
  }
  encode_record(StateHashRecord{4, 0xABCDEF}, out);
  encode_record(GapRecord{3}, out);
  encode_record(EndRecord{5, 3}, out);
  std::ofstream(argv[1], std::ios::binary)
      .write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  return 0;
}
