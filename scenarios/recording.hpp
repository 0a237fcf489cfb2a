// Session recordings (Box2D-style, docs/scenarios.md "Recording format"): a versioned header with
// the seed and the full case text, then per tick the device inputs and events, and a state hash
// every hash_interval_ticks. Every record is framed with its length and CRC-32C, so a recording
// cut off by a crash reads up to its last whole record, and damage is detected, never trusted.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "base/expected.hpp"
#include "haptics/sample.hpp"

namespace hysim::scenarios {

//! The recording format this build writes and reads.
inline constexpr std::uint32_t kRecordingFormat = 1;
//! The file's first 8 bytes.
inline constexpr std::array<char, 8> kRecordingMagic{'H', 'Y', 'S', 'I', 'M', 'R', 'E', 'C'};
//! Bytes of a record frame before its payload.
inline constexpr std::size_t kFrameHeaderBytes = 16;
//! Device roles (scope, instrument, ...) one recording can carry.
inline constexpr std::size_t kMaxRoles = 4;
//! Events one tick record can carry.
inline constexpr std::size_t kMaxEventsPerTick = 8;
//! Largest payload of one record [bytes] (the header, with the case text, is the largest).
inline constexpr std::uint32_t kMaxRecordPayload = 2u << 20;
//! How far past a damaged frame the reader looks for an intact one before judging [bytes]: more
//! than two of the largest frames, so an intact record after the damage is always found.
inline constexpr std::size_t kTailScanBytes = 2 * (kFrameHeaderBytes + kMaxRecordPayload) + (1u << 20);
//! A zero run this long at the end of the scan is a zero-filled tail, even if the stream goes on.
inline constexpr std::size_t kZeroRunBytes = 1u << 20;

//! What the recording is of; the first record of every recording.
struct RecordingHeader {
  std::uint32_t format_version = kRecordingFormat;
  std::string build_version;                //!< e.g. "hysim 0.1.0 (git abc123)"
  std::uint64_t seed = 0;                   //!< the session seed
  std::uint64_t tick_period_ns = 1000000;   //!< [ns] fixed timestep
  std::uint32_t hash_interval_ticks = 100;  //!< a StateHashRecord every this many ticks
  std::int64_t created_unix_s = 0;          //!< [s] wall-clock creation time, informative only
  std::string case_file;                    //!< the case file's name as given
  std::string case_text;                    //!< the case file's full text
  std::vector<std::string> roles;           //!< device role names; TickRecord::roles index them
};

//! A discrete input of one tick (key press, menu choice, ...); codes are defined by the runtime.
struct Event {
  std::uint32_t code = 0;
  std::uint32_t arg = 0;
  double value = 0.0;
};

//! The inputs of one tick: one DeviceSample per role present, and the tick's events.
struct TickRecord {
  std::uint64_t tick = 0;
  std::uint8_t sample_count = 0;                //!< <= kMaxRoles
  std::array<std::uint8_t, kMaxRoles> roles{};  //!< role index of each sample
  std::array<haptics::DeviceSample, kMaxRoles> samples{};
  std::uint8_t event_count = 0;  //!< <= kMaxEventsPerTick
  std::array<Event, kMaxEventsPerTick> events{};
};

//! The simulation state's hash after a tick.
struct StateHashRecord {
  std::uint64_t tick = 0;
  std::uint64_t hash = 0;
};

//! Records lost before the next one (the writer's ring was full): a replay cannot pass this.
struct GapRecord {
  std::uint64_t dropped = 0;
};

//! The last record of a recording closed normally.
struct EndRecord {
  std::uint64_t records = 0;  //!< tick and hash records written
  std::uint64_t dropped = 0;  //!< records lost in all
};

using Record = std::variant<TickRecord, StateHashRecord, GapRecord, EndRecord>;

//! Record kinds on disk.
enum class RecordKind : std::uint16_t { header = 1, tick = 2, state_hash = 3, gap = 4, end = 5 };

//! Bytes before the first record: magic, format version, CRC-32C of those 12 bytes.
inline constexpr std::size_t kPrologueBytes = 16;

//! Appends the file prologue and the header record to `out`.
void encode_prologue_and_header(const RecordingHeader& header, std::vector<std::byte>& out);
//! Appends one framed record to `out`.
void encode_record(const Record& record, std::vector<std::byte>& out);

//! Reads a recording record by record (the whole file is never needed in memory).
class RecordingReader {
 public:
  //! Opens a file and reads its prologue and header; `name` labels errors (default: the path).
  static Expected<RecordingReader> open(const std::filesystem::path& path);
  //! Reads from bytes already in memory.
  static Expected<RecordingReader> from_bytes(std::string bytes, std::string name = "<memory>");

  const RecordingHeader& header() const { return header_; }
  //! The next record, nothing at the end, or an error naming the byte offset of the damage.
  Expected<std::optional<Record>> next();
  //! At the end: true if the file stopped mid-record or before an EndRecord (crash, power loss).
  bool truncated() const { return truncated_; }
  //! At the end: true if the EndRecord was read.
  bool complete() const { return complete_; }
  //! Byte offset of the next record.
  std::uint64_t offset() const { return offset_; }
  //! At a truncated end: bytes of the unreadable tail that were looked at (0 for a clean cut).
  std::uint64_t tail_bytes() const { return tail_bytes_; }
  //! At a truncated end: the tail was a zero run that had not ended when the reader gave up.
  bool tail_endless() const { return tail_endless_; }

 private:
  RecordingReader(std::unique_ptr<std::istream> in, std::string name);
  Status read_start();
  //! Reads one whole, intact frame into payload_; nothing at a clean or truncated end.
  Expected<std::optional<RecordKind>> read_frame(bool header_pending);
  Error damaged(std::uint64_t at, const std::string& what) const;
  //! A frame at `at` failed `what`: damage if an intact frame follows, else a crash tail (nothing).
  //! `seen` and the rest of the stream (a bounded look) are zeros.
  bool zero_until_end(std::span<const std::byte> seen);
  Expected<std::optional<RecordKind>> bad_frame(std::uint64_t at, std::vector<std::byte> seen, const std::string& what);

  std::unique_ptr<std::istream> in_;
  std::string name_;
  RecordingHeader header_;
  std::vector<std::byte> payload_;
  std::uint64_t offset_ = 0;
  std::uint64_t last_tick_ = 0;
  std::uint64_t tail_bytes_ = 0;
  std::uint64_t records_ = 0;      // tick and state-hash records read, checked against the end record
  std::uint64_t gap_dropped_ = 0;  // records the gap records say were lost
  std::uint64_t last_hash_tick_ = 0;
  bool any_hash_ = false;
  bool any_tick_ = false;
  bool tail_endless_ = false;
  bool truncated_ = false;
  bool complete_ = false;
  bool done_ = false;
};

//! A recording read completely into memory.
struct Recording {
  RecordingHeader header;
  std::vector<Record> records;
  bool truncated = false;
  bool complete = false;
  std::uint64_t tail_bytes = 0;  //!< unreadable bytes looked at after the last whole record
  bool tail_endless = false;     //!< the zero tail had not ended when reading gave up
};
Expected<Recording> read_recording(const std::filesystem::path& path);
Expected<Recording> read_recording_bytes(std::string bytes, std::string name = "<memory>");

}  // namespace hysim::scenarios
