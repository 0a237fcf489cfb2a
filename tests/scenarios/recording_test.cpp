#include "scenarios/recording.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "base/checksum.hpp"
#include "scenarios/recording_writer.hpp"

namespace hysim::scenarios {
namespace {

namespace fs = std::filesystem;

RecordingHeader make_header() {
  RecordingHeader h;
  h.build_version = "hysim test";
  h.seed = 0xDEADBEEFCAFEF00DULL;
  h.created_unix_s = 1700000000;
  h.case_file = "cases/random.toml";
  h.case_text = "format = 1\ntitle = \"t\"\n";
  h.roles = {"scope", "instrument"};
  return h;
}

TickRecord make_tick(std::uint64_t tick) {
  TickRecord t;
  t.tick = tick;
  t.sample_count = 2;
  for (std::uint8_t r = 0; r < 2; ++r) {
    t.roles[r] = r;
    auto& s = t.samples[r];
    s.sequence = tick * 2 + r;
    s.time_s = static_cast<double>(tick) * 1e-3;
    s.position_m = {0.01 * std::sin(static_cast<double>(tick)), -0.002 * r, 1e-3 * static_cast<double>(tick % 7)};
    s.orientation_wxyz = {std::cos(0.001 * static_cast<double>(tick)), 0, std::sin(0.001 * static_cast<double>(tick)),
                          0};
    s.translation_rate = {0.5, -0.25, 0.125};
    s.rotation_rate = {-1.0, 1.0, 0.0};
    s.lens_rotation_rad = 0.3;
    s.gripper = r * 0.5;
    s.inflow = 0.7;
    s.outflow = 0.2;
    s.buttons = static_cast<std::uint32_t>(tick & 0x5);
    s.connected = (tick % 3) != 0;
  }
  t.event_count = static_cast<std::uint8_t>(tick % 3);
  for (std::uint8_t e = 0; e < t.event_count; ++e) t.events[e] = {100u + e, static_cast<std::uint32_t>(tick), 0.5 * e};
  return t;
}

bool same_sample(const haptics::DeviceSample& a, const haptics::DeviceSample& b) {
  return a.sequence == b.sequence && a.time_s == b.time_s && a.position_m == b.position_m &&
         a.orientation_wxyz == b.orientation_wxyz && a.translation_rate == b.translation_rate &&
         a.rotation_rate == b.rotation_rate && a.lens_rotation_rad == b.lens_rotation_rad && a.gripper == b.gripper &&
         a.inflow == b.inflow && a.outflow == b.outflow && a.buttons == b.buttons && a.connected == b.connected;
}

bool same_tick(const TickRecord& a, const TickRecord& b) {
  if (a.tick != b.tick || a.sample_count != b.sample_count || a.event_count != b.event_count) return false;
  for (std::size_t i = 0; i < a.sample_count; ++i)
    if (a.roles[i] != b.roles[i] || !same_sample(a.samples[i], b.samples[i])) return false;
  for (std::size_t i = 0; i < a.event_count; ++i)
    if (a.events[i].code != b.events[i].code || a.events[i].arg != b.events[i].arg ||
        a.events[i].value != b.events[i].value)
      return false;
  return true;
}

// A small recording in memory: header, 5 ticks, one hash, end; with the byte offset after each record.
struct Small {
  std::string bytes;
  std::vector<std::size_t> ends;  // offset just after the header and after each record
  std::vector<Record> records;
};

Small small_recording() {
  Small s;
  std::vector<std::byte> out;
  encode_prologue_and_header(make_header(), out);
  s.ends.push_back(out.size());
  for (std::uint64_t t = 1; t <= 5; ++t) s.records.emplace_back(make_tick(t));
  s.records.emplace_back(StateHashRecord{5, 0x1234});
  s.records.emplace_back(EndRecord{6, 0});
  for (const auto& r : s.records) {
    encode_record(r, out);
    s.ends.push_back(out.size());
  }
  s.bytes.assign(reinterpret_cast<const char*>(out.data()), out.size());
  return s;
}

TEST(Recording, RoundTripInMemory) {
  const Small s = small_recording();
  const auto rec = read_recording_bytes(s.bytes);
  ASSERT_TRUE(rec) << rec.error().message;
  const auto h = make_header();
  EXPECT_EQ(rec->header.seed, h.seed);
  EXPECT_EQ(rec->header.build_version, h.build_version);
  EXPECT_EQ(rec->header.case_text, h.case_text);
  EXPECT_EQ(rec->header.case_file, h.case_file);
  EXPECT_EQ(rec->header.roles, h.roles);
  EXPECT_EQ(rec->header.tick_period_ns, 1000000u);
  EXPECT_EQ(rec->header.hash_interval_ticks, 100u);
  EXPECT_EQ(rec->header.created_unix_s, h.created_unix_s);
  ASSERT_EQ(rec->records.size(), 7u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(same_tick(std::get<TickRecord>(rec->records[i]), make_tick(i + 1)));
  EXPECT_EQ(std::get<StateHashRecord>(rec->records[5]).hash, 0x1234u);
  EXPECT_TRUE(rec->complete);
  EXPECT_FALSE(rec->truncated);
}

TEST(Recording, LayoutStartsWithMagicAndVersion) {
  const Small s = small_recording();
  EXPECT_EQ(s.bytes.substr(0, 8), "HYSIMREC");
  EXPECT_EQ(static_cast<unsigned char>(s.bytes[8]), kRecordingFormat);
  // First frame: payload size, kind 1 (header), flags 0.
  EXPECT_EQ(static_cast<unsigned char>(s.bytes[kPrologueBytes + 4]), 1u);
  const auto h = make_header();
  const std::size_t payload = 8 + 8 + 4 + 8 + (4 + h.build_version.size()) + (4 + h.case_file.size()) +
                              (4 + h.case_text.size()) + 1 + (4 + 5) + (4 + 10);
  EXPECT_EQ(s.ends[0], kPrologueBytes + kFrameHeaderBytes + payload);
  // A tick with 2 samples of 157 bytes and no events: tick 8, count 1, 2 x (role 1 + 157), count 1.
  EXPECT_EQ(s.ends[3] - s.ends[2], kFrameHeaderBytes + 8 + 1 + 2 * (1 + 157) + 1);  // tick 3: 0 events
}

// Cut at every byte: before the header is whole it is a clear error; after, every whole record
// before the cut is read, the recording is marked truncated, and nothing is invented.
TEST(Recording, TruncationAtEveryByteOffset) {
  const Small s = small_recording();
  for (std::size_t cut = 0; cut < s.bytes.size(); ++cut) {
    const auto rec = read_recording_bytes(s.bytes.substr(0, cut), "cut.rec");
    if (cut < s.ends[0]) {
      ASSERT_FALSE(rec) << cut;
      EXPECT_EQ(rec.error().message.rfind("cut.rec: truncated recording", 0), 0u) << cut << rec.error().message;
      continue;
    }
    ASSERT_TRUE(rec) << cut << ": " << rec.error().message;
    std::size_t whole = 0;
    while (whole + 1 < s.ends.size() && s.ends[whole + 1] <= cut) ++whole;
    ASSERT_EQ(rec->records.size(), whole) << cut;
    EXPECT_TRUE(rec->truncated) << cut;
    EXPECT_FALSE(rec->complete) << cut;
    for (std::size_t i = 0; i < whole && i < 5; ++i)
      EXPECT_TRUE(same_tick(std::get<TickRecord>(rec->records[i]), make_tick(i + 1)));
  }
}

TEST(Recording, ZeroFilledTailAfterPowerLossReadsAsTruncated) {
  const Small s = small_recording();
  std::string bytes = s.bytes.substr(0, s.ends[3]) + std::string(4096, '\0');
  const auto rec = read_recording_bytes(bytes);
  ASSERT_TRUE(rec) << rec.error().message;
  EXPECT_EQ(rec->records.size(), 3u);
  EXPECT_TRUE(rec->truncated);
}

// Every single-bit flip anywhere is detected: an error, never a crash and never a changed record.
// A flip in the last record cannot be told from the garbage a crash leaves at the end of a file,
// so there it reads as a truncated recording of exactly the records before it.
TEST(Recording, EveryBitFlipIsDetected) {
  const Small s = small_recording();
  const std::size_t last_record = s.ends[s.ends.size() - 2];
  for (std::size_t bit = 0; bit < s.bytes.size() * 8; ++bit) {
    std::string bytes = s.bytes;
    bytes[bit / 8] = static_cast<char>(bytes[bit / 8] ^ (1 << (bit % 8)));
    const auto rec = read_recording_bytes(bytes, "flip.rec");
    if (bit / 8 >= last_record && rec) {
      EXPECT_TRUE(rec->truncated) << bit;
      EXPECT_FALSE(rec->complete) << bit;
      ASSERT_EQ(rec->records.size(), s.records.size() - 1) << bit;
      continue;
    }
    ASSERT_FALSE(rec) << "bit " << bit << " undetected";
    EXPECT_EQ(rec.error().message.rfind("flip.rec: ", 0), 0u) << rec.error().message;
  }
}

// Filesystems zero-fill whole pages after a crash, so the zeros start anywhere, mostly inside a
// record: every start gives the whole records before it, marked truncated.
TEST(Recording, ZerosFromAnyByteToTheEndReadAsTruncated) {
  const Small s = small_recording();
  for (std::size_t from = s.ends[0]; from < s.bytes.size(); ++from) {
    const std::string bytes = s.bytes.substr(0, from) + std::string(5000, '\0');
    const auto rec = read_recording_bytes(bytes, "zeros.rec");
    ASSERT_TRUE(rec) << from << ": " << rec.error().message;
    std::size_t same = from;  // the file is unchanged up to here (its own bytes may be zeros)
    while (same < s.bytes.size() && s.bytes[same] == '\0') ++same;
    std::size_t whole = 0;
    while (whole + 1 < s.ends.size() && s.ends[whole + 1] <= same) ++whole;
    EXPECT_EQ(rec->records.size(), whole) << from;
    const bool closed = whole == s.records.size();  // the end record was whole: zeros after it are no data
    EXPECT_EQ(rec->truncated, !closed) << from;
    EXPECT_EQ(rec->complete, closed) << from;
  }
}

TEST(Recording, AGarbageTailReadsAsTruncated) {
  const Small s = small_recording();
  std::string garbage;
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 3000; ++i) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    garbage += static_cast<char>(x & 0xFF);
  }
  const std::string bytes = s.bytes.substr(0, s.ends[3] + 7) + garbage;
  const auto rec = read_recording_bytes(bytes, "garbage.rec");
  ASSERT_TRUE(rec) << rec.error().message;
  EXPECT_EQ(rec->records.size(), 3u);
  EXPECT_TRUE(rec->truncated);
  EXPECT_EQ(rec->tail_bytes, bytes.size() - s.ends[3]);
}

TEST(Recording, DamageFollowedByAnIntactRecordIsDamage) {
  const Small s = small_recording();
  std::string bytes = s.bytes;
  bytes[s.ends[1] + 20] ^= 0x40;  // inside tick 2's payload
  const auto rec = read_recording_bytes(bytes, "damaged.rec");
  ASSERT_FALSE(rec);
  EXPECT_EQ(rec.error().message, "damaged.rec: damaged recording at byte " + std::to_string(s.ends[1]) +
                                     ": record payload checksum mismatch; an intact record follows at byte " +
                                     std::to_string(s.ends[2]) + " (allowed: an intact hysim recording, format 1)");
}

// A stream of zeros that never ends (a pipe) is given up on after a bounded look, as a zero tail.
TEST(Recording, AnEndlessZeroTailIsGivenUpOn) {
  const Small s = small_recording();
  const std::string bytes = s.bytes.substr(0, s.ends[2]) + std::string(kTailScanBytes + (1u << 20), '\0');
  const auto rec = read_recording_bytes(bytes, "endless.rec");
  ASSERT_TRUE(rec) << rec.error().message;
  EXPECT_EQ(rec->records.size(), 2u);
  EXPECT_TRUE(rec->tail_endless);
  EXPECT_EQ(rec->tail_bytes, kTailScanBytes);
}

std::string with_records(const std::vector<Record>& records) {
  std::vector<std::byte> out;
  encode_prologue_and_header(make_header(), out);
  for (const auto& r : records) encode_record(r, out);
  return std::string(reinterpret_cast<const char*>(out.data()), out.size());
}

// Counts stored in the file are checked against what is read, with checksums that match.
TEST(Recording, StoredCountsAreCheckedAgainstWhatIsRead) {
  Small s = small_recording();
  auto records = s.records;
  records.insert(records.end() - 1, StateHashRecord{5, 0x99});  // a second hash of tick 5
  auto rec = read_recording_bytes(with_records(records), "extra.rec");
  ASSERT_FALSE(rec);
  EXPECT_NE(rec.error().message.find("state hash of tick 5 does not follow its tick record"), std::string::npos);

  records = s.records;
  records.insert(records.end() - 1, StateHashRecord{99, 0x99});  // a hash of a tick never recorded
  rec = read_recording_bytes(with_records(records), "ahead.rec");
  ASSERT_FALSE(rec);
  EXPECT_NE(rec.error().message.find("state hash of tick 99"), std::string::npos);

  records = s.records;
  records.back() = EndRecord{7, 0};  // 6 were written
  rec = read_recording_bytes(with_records(records), "count.rec");
  ASSERT_FALSE(rec);
  EXPECT_NE(rec.error().message.find("the end record counts 7 records and 0 dropped, but 6 were read"),
            std::string::npos);
}

TEST(Recording, OtherFormatVersionAndOtherFilesGetClearErrors) {
  Small s = small_recording();
  std::string v2 = s.bytes;
  v2[8] = 2;
  // Re-seal the prologue so only the version differs.
  const auto crc = base::crc32c(std::as_bytes(std::span(v2.data(), 12)));
  for (int i = 0; i < 4; ++i) v2[12 + i] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  const auto rec = read_recording_bytes(v2, "v2.rec");
  ASSERT_FALSE(rec);
  EXPECT_EQ(rec.error().message, "v2.rec: recording format version 2 is not read by this build (allowed: 1)");
  const auto toml = read_recording_bytes("format = 1\n", "case.toml");
  ASSERT_FALSE(toml);
  EXPECT_NE(toml.error().message.find("not a hysim recording"), std::string::npos);
  const auto missing = read_recording("/nonexistent/x.rec");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);
  // Trailing data after the end record.
  const auto trailing = read_recording_bytes(s.bytes + s.bytes.substr(s.ends[0], s.ends[1] - s.ends[0]), "t.rec");
  ASSERT_FALSE(trailing);
  EXPECT_NE(trailing.error().message.find("data after the end record"), std::string::npos);
}

TEST(Recording, StreamingReaderYieldsRecordsInOrder) {
  const Small s = small_recording();
  auto reader = RecordingReader::from_bytes(s.bytes);
  ASSERT_TRUE(reader);
  EXPECT_EQ(reader->offset(), s.ends[0]);
  std::size_t n = 0;
  for (;;) {
    auto r = reader->next();
    ASSERT_TRUE(r);
    if (!*r) break;
    ++n;
    EXPECT_EQ(reader->offset(), s.ends[n]);
  }
  EXPECT_EQ(n, 7u);
  EXPECT_TRUE(reader->complete());
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / ("hysim_" + std::to_string(::getpid()) + "_" + name);
}

TEST(RecordingWriter, RoundTripThroughTheBackgroundWriter) {
  const auto path = temp_file("writer.rec");
  {
    auto writer = RecordingWriter::open(path, make_header(), {.ring_capacity = 1 << 14});
    ASSERT_TRUE(writer) << writer.error().message;
    for (std::uint64_t t = 1; t <= 3000; ++t) {
      ASSERT_TRUE((*writer)->push(make_tick(t)));
      if (t % 100 == 0) {
        ASSERT_TRUE((*writer)->push(StateHashRecord{t, t * 31}));
      }
    }
    ASSERT_TRUE((*writer)->close());
    EXPECT_EQ((*writer)->dropped(), 0u);
  }
  const auto rec = read_recording(path);
  ASSERT_TRUE(rec) << rec.error().message;
  ASSERT_EQ(rec->records.size(), 3000u + 30u + 1u);
  std::size_t i = 0;
  for (std::uint64_t t = 1; t <= 3000; ++t) {
    ASSERT_TRUE(same_tick(std::get<TickRecord>(rec->records[i++]), make_tick(t))) << t;
    if (t % 100 == 0) {
      EXPECT_EQ(std::get<StateHashRecord>(rec->records[i++]).hash, t * 31);
    }
  }
  EXPECT_EQ(std::get<EndRecord>(rec->records.back()).records, 3030u);
  EXPECT_TRUE(rec->complete);
  fs::remove(path);
}

// A tick thread pushing far faster than 1 kHz into a tiny ring: drops are counted, never block,
// and the file says exactly where records are missing. Run under TSan too.
TEST(RecordingWriter, FullRingDropsAndCountsButNeverBlocks) {
  const auto path = temp_file("drops.rec");
  constexpr std::uint64_t kTicks = 50000;
  std::uint64_t accepted = 0;
  {
    auto writer = RecordingWriter::open(path, make_header(),
                                        {.ring_capacity = 16, .poll_interval = std::chrono::milliseconds(1)});
    ASSERT_TRUE(writer);
    std::thread tick([&] {
      for (std::uint64_t t = 1; t <= kTicks; ++t) accepted += (*writer)->push(make_tick(t)) ? 1 : 0;
    });
    tick.join();
    ASSERT_TRUE((*writer)->close());
    EXPECT_EQ(accepted + (*writer)->dropped(), kTicks);
  }
  const auto rec = read_recording(path);
  ASSERT_TRUE(rec) << rec.error().message;
  std::uint64_t ticks = 0, gaps = 0, last = 0;
  for (const auto& r : rec->records) {
    if (const auto* t = std::get_if<TickRecord>(&r)) {
      ++ticks;
      EXPECT_GT(t->tick, last);
      last = t->tick;
    }
    if (const auto* g = std::get_if<GapRecord>(&r)) gaps += g->dropped;
  }
  EXPECT_EQ(ticks, accepted);
  EXPECT_EQ(ticks + gaps, kTicks);
  EXPECT_EQ(std::get<EndRecord>(rec->records.back()).dropped, kTicks - accepted);
  fs::remove(path);
}

// While the session runs (no close), what was pushed reaches the file and reads back as a
// truncated recording, as after a crash.
TEST(RecordingWriter, OpenRecordingIsReadableUpToItsLastWholeRecord) {
  const auto path = temp_file("open.rec");
  auto writer = RecordingWriter::open(path, make_header());
  ASSERT_TRUE(writer);
  for (std::uint64_t t = 1; t <= 50; ++t) ASSERT_TRUE((*writer)->push(make_tick(t)));
  std::size_t seen = 0;
  for (int attempt = 0; attempt < 500 && seen < 50; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto rec = read_recording(path);
    ASSERT_TRUE(rec) << rec.error().message;
    EXPECT_FALSE(rec->complete);
    seen = rec->records.size();
  }
  EXPECT_EQ(seen, 50u);
  ASSERT_TRUE((*writer)->close());
  fs::remove(path);
}

TEST(RecordingWriter, UnwritablePathIsAnError) {
  const auto writer = RecordingWriter::open("/nonexistent-dir/x.rec", make_header());
  ASSERT_FALSE(writer);
  EXPECT_NE(writer.error().message.find("/nonexistent-dir/x.rec: cannot create recording"), std::string::npos);
}

}  // namespace
}  // namespace hysim::scenarios
