#include "scenarios/recording.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/checksum.hpp"

namespace hysim::scenarios {

namespace {

// Little-endian field writers.
void put_u8(std::vector<std::byte>& out, std::uint8_t v) { out.push_back(static_cast<std::byte>(v)); }
void put_u16(std::vector<std::byte>& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFu));
}
void put_f64(std::vector<std::byte>& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }
void put_str(std::vector<std::byte>& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  for (const char c : s) out.push_back(static_cast<std::byte>(c));
}
std::uint32_t get_u32_at(const std::byte* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(p[i])) << (8 * i);
  return v;
}

// Bounds-checked little-endian field reader over one payload.
class Cursor {
 public:
  explicit Cursor(std::span<const std::byte> bytes) : bytes_(bytes) {}
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == bytes_.size(); }
  std::uint64_t uint(int size) {
    if (!ok_ || bytes_.size() - pos_ < static_cast<std::size_t>(size)) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i)
      v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes_[pos_ + i])) << (8 * i);
    pos_ += static_cast<std::size_t>(size);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(uint(1)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(uint(4)); }
  std::uint64_t u64() { return uint(8); }
  double f64() { return std::bit_cast<double>(uint(8)); }
  std::string str(std::size_t max) {
    const std::uint32_t n = u32();
    if (!ok_ || n > max || bytes_.size() - pos_ < n) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

void frame(RecordKind kind, const std::vector<std::byte>& payload, std::vector<std::byte>& out) {
  const std::size_t start = out.size();
  put_u32(out, static_cast<std::uint32_t>(payload.size()));
  put_u16(out, static_cast<std::uint16_t>(kind));
  put_u16(out, 0);
  put_u32(out, base::crc32c(payload));
  put_u32(out, base::crc32c(std::span(out).subspan(start, 12)));
  out.insert(out.end(), payload.begin(), payload.end());
}

void put_sample(std::vector<std::byte>& out, const haptics::DeviceSample& s) {
  put_u64(out, s.sequence);
  put_f64(out, s.time_s);
  for (const double v : s.position_m) put_f64(out, v);
  for (const double v : s.orientation_wxyz) put_f64(out, v);
  for (const double v : s.translation_rate) put_f64(out, v);
  for (const double v : s.rotation_rate) put_f64(out, v);
  put_f64(out, s.lens_rotation_rad);
  put_f64(out, s.gripper);
  put_f64(out, s.inflow);
  put_f64(out, s.outflow);
  put_u32(out, s.buttons);
  put_u8(out, s.connected ? 1 : 0);
}

haptics::DeviceSample get_sample(Cursor& c) {
  haptics::DeviceSample s;
  s.sequence = c.u64();
  s.time_s = c.f64();
  for (double& v : s.position_m) v = c.f64();
  for (double& v : s.orientation_wxyz) v = c.f64();
  for (double& v : s.translation_rate) v = c.f64();
  for (double& v : s.rotation_rate) v = c.f64();
  s.lens_rotation_rad = c.f64();
  s.gripper = c.f64();
  s.inflow = c.f64();
  s.outflow = c.f64();
  s.buttons = c.u32();
  const std::uint8_t connected = c.u8();
  if (connected > 1) c.uint(1 << 30);  // not a bool: poisons the cursor
  s.connected = connected == 1;
  return s;
}

constexpr std::size_t kMaxBuildVersion = 256;
constexpr std::size_t kMaxCaseFileName = 4096;
constexpr std::size_t kMaxRoleName = 64;

}  // namespace

void encode_prologue_and_header(const RecordingHeader& header, std::vector<std::byte>& out) {
  const std::size_t start = out.size();
  for (const char c : kRecordingMagic) out.push_back(static_cast<std::byte>(c));
  put_u32(out, header.format_version);
  put_u32(out, base::crc32c(std::span(out).subspan(start, 12)));
  std::vector<std::byte> p;
  put_u64(p, header.seed);
  put_u64(p, header.tick_period_ns);
  put_u32(p, header.hash_interval_ticks);
  put_u64(p, static_cast<std::uint64_t>(header.created_unix_s));
  put_str(p, header.build_version);
  put_str(p, header.case_file);
  put_str(p, header.case_text);
  put_u8(p, static_cast<std::uint8_t>(header.roles.size()));
  for (const auto& role : header.roles) put_str(p, role);
  frame(RecordKind::header, p, out);
}

void encode_record(const Record& record, std::vector<std::byte>& out) {
  std::vector<std::byte> p;
  if (const auto* t = std::get_if<TickRecord>(&record)) {
    put_u64(p, t->tick);
    put_u8(p, t->sample_count);
    for (std::size_t i = 0; i < t->sample_count && i < kMaxRoles; ++i) {
      put_u8(p, t->roles[i]);
      put_sample(p, t->samples[i]);
    }
    put_u8(p, t->event_count);
    for (std::size_t i = 0; i < t->event_count && i < kMaxEventsPerTick; ++i) {
      put_u32(p, t->events[i].code);
      put_u32(p, t->events[i].arg);
      put_f64(p, t->events[i].value);
    }
    frame(RecordKind::tick, p, out);
  } else if (const auto* h = std::get_if<StateHashRecord>(&record)) {
    put_u64(p, h->tick);
    put_u64(p, h->hash);
    frame(RecordKind::state_hash, p, out);
  } else if (const auto* g = std::get_if<GapRecord>(&record)) {
    put_u64(p, g->dropped);
    frame(RecordKind::gap, p, out);
  } else if (const auto* e = std::get_if<EndRecord>(&record)) {
    put_u64(p, e->records);
    put_u64(p, e->dropped);
    frame(RecordKind::end, p, out);
  }
}

RecordingReader::RecordingReader(std::unique_ptr<std::istream> in, std::string name)
    : in_(std::move(in)), name_(std::move(name)) {}

Error RecordingReader::damaged(std::uint64_t at, const std::string& what) const {
  return fail(name_ + ": damaged recording at byte " + std::to_string(at) + ": " + what +
              " (allowed: an intact hysim recording, format " + std::to_string(kRecordingFormat) + ")");
}

bool RecordingReader::zero_until_end(std::span<const std::byte> seen) {
  for (const std::byte b : seen)
    if (b != std::byte{0}) return false;
  std::array<char, 1 << 16> chunk{};
  for (std::size_t looked = seen.size(); looked < kTailScanBytes;) {
    in_->read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in_->gcount());
    for (std::size_t i = 0; i < got; ++i)
      if (chunk[i] != 0) return false;
    looked += got;
    if (got == 0 || !*in_) return true;
  }
  return true;
}

// A frame that fails its checks is either damage inside the recording or the tail a crash or a
// power loss leaves after the last synced record: zeros (filesystems zero-fill whole pages) or
// garbage. It is a tail when no intact frame follows it. The scan is bounded, so a stream that
// never ends (a pipe of zeros) is given up on, never waited for.
Expected<std::optional<RecordKind>> RecordingReader::bad_frame(std::uint64_t at, std::vector<std::byte> seen,
                                                               const std::string& what) {
  std::vector<std::byte>& tail = seen;
  bool at_eof = false;
  std::array<char, 1 << 16> chunk{};
  while (tail.size() < kTailScanBytes) {
    in_->read(chunk.data(),
              static_cast<std::streamsize>(std::min<std::size_t>(chunk.size(), kTailScanBytes - tail.size())));
    const auto got = static_cast<std::size_t>(in_->gcount());
    for (std::size_t i = 0; i < got; ++i) tail.push_back(static_cast<std::byte>(chunk[i]));
    if (got == 0 || !*in_) {
      at_eof = true;
      break;
    }
  }
  for (std::size_t o = 1; o + kFrameHeaderBytes <= tail.size(); ++o) {
    const std::span<const std::byte> fh(tail.data() + o, kFrameHeaderBytes);
    if (base::crc32c(fh.first(12)) != get_u32_at(fh.data() + 12)) continue;
    const std::uint32_t size = get_u32_at(fh.data());
    const std::uint32_t kind = get_u32_at(fh.data() + 4);
    if ((kind >> 16) != 0 || size > kMaxRecordPayload || kind < 1 || kind > 5) continue;
    if (o + kFrameHeaderBytes + size <= tail.size() &&
        base::crc32c(std::span<const std::byte>(tail.data() + o + kFrameHeaderBytes, size)) !=
            get_u32_at(fh.data() + 8))
      continue;
    return damaged(at, what + "; an intact record follows at byte " + std::to_string(at + o));
  }
  bool zeros = true;
  const std::size_t zero_from = tail.size() > kZeroRunBytes ? tail.size() - kZeroRunBytes : 0;
  for (std::size_t i = zero_from; i < tail.size(); ++i) zeros = zeros && tail[i] == std::byte{0};
  if (!at_eof && !zeros)
    return damaged(at, what + "; no intact record in the next " + std::to_string(tail.size()) + " bytes");
  truncated_ = true;
  tail_bytes_ = tail.size();
  tail_endless_ = !at_eof;
  return std::optional<RecordKind>{};
}

Expected<RecordingReader> RecordingReader::open(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return fail(path.string() + ": is a folder (allowed: a hysim recording file)");
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) return fail(path.string() + ": cannot open recording (allowed: a readable hysim recording file)");
  RecordingReader reader(std::move(file), path.string());
  if (auto s = reader.read_start(); !s) return s.error();
  return reader;
}

Expected<RecordingReader> RecordingReader::from_bytes(std::string bytes, std::string name) {
  RecordingReader reader(std::make_unique<std::istringstream>(std::move(bytes)), std::move(name));
  if (auto s = reader.read_start(); !s) return s.error();
  return reader;
}

Status RecordingReader::read_start() {
  std::array<std::byte, kPrologueBytes> pro{};
  in_->read(reinterpret_cast<char*>(pro.data()), pro.size());
  const auto got = static_cast<std::size_t>(in_->gcount());
  if (got < kRecordingMagic.size() || std::memcmp(pro.data(), kRecordingMagic.data(), kRecordingMagic.size()) != 0) {
    if (got < kRecordingMagic.size() && std::memcmp(pro.data(), kRecordingMagic.data(), got) == 0)
      return fail(name_ + ": truncated recording: " + std::to_string(got) + " bytes, ends inside the file prologue");
    return fail(name_ + ": not a hysim recording (allowed: a file starting with \"HYSIMREC\")");
  }
  if (got < kPrologueBytes)
    return fail(name_ + ": truncated recording: " + std::to_string(got) + " bytes, ends inside the file prologue");
  if (base::crc32c(std::span(pro).first(12)) != get_u32_at(pro.data() + 12))
    return damaged(0, "prologue checksum mismatch");
  const std::uint32_t version = get_u32_at(pro.data() + 8);
  if (version != kRecordingFormat)
    return fail(name_ + ": recording format version " + std::to_string(version) +
                " is not read by this build (allowed: " + std::to_string(kRecordingFormat) + ")");
  offset_ = kPrologueBytes;
  // The header record, which must come first and be whole.
  const std::uint64_t at = offset_;
  auto kind = read_frame(true);
  if (!kind) return kind.error();
  if (!*kind)
    return fail(name_ +
                ": truncated recording: ends before its header record is whole (allowed: a recording with a header)");
  if (**kind != RecordKind::header) return damaged(at, "the first record is not the header");
  Cursor c(payload_);
  header_.format_version = version;
  header_.seed = c.u64();
  header_.tick_period_ns = c.u64();
  header_.hash_interval_ticks = c.u32();
  header_.created_unix_s = static_cast<std::int64_t>(c.u64());
  header_.build_version = c.str(kMaxBuildVersion);
  header_.case_file = c.str(kMaxCaseFileName);
  header_.case_text = c.str(kMaxRecordPayload);
  const std::uint8_t roles = c.u8();
  if (roles > kMaxRoles)
    return damaged(at, std::to_string(roles) + " device roles (at most " + std::to_string(kMaxRoles) + ")");
  for (std::uint8_t i = 0; i < roles; ++i) header_.roles.push_back(c.str(kMaxRoleName));
  if (!c.ok() || !c.at_end()) return damaged(at, "malformed header record");
  if (header_.tick_period_ns == 0 || header_.hash_interval_ticks == 0)
    return damaged(at, "zero tick period or hash interval");
  return Status::ok();
}

Expected<std::optional<RecordKind>> RecordingReader::read_frame(bool header_pending) {
  const std::uint64_t at = offset_;
  std::array<std::byte, kFrameHeaderBytes> fh{};
  in_->read(reinterpret_cast<char*>(fh.data()), fh.size());
  const auto got = static_cast<std::size_t>(in_->gcount());
  if (got == 0) {
    truncated_ = !complete_;
    return std::optional<RecordKind>{};
  }
  if (complete_) {
    // Zeros after a closed recording are a crash's zero-filled page, not data.
    if (!zero_until_end(std::span(fh).first(got))) return damaged(at, "data after the end record");
    return std::optional<RecordKind>{};
  }
  if (got < fh.size()) {
    truncated_ = true;
    return std::optional<RecordKind>{};
  }
  const std::uint32_t size = get_u32_at(fh.data());
  const std::uint32_t kind_and_flags = get_u32_at(fh.data() + 4);
  const std::uint32_t payload_crc = get_u32_at(fh.data() + 8);
  const auto frame_bytes = [&fh] { return std::vector<std::byte>(fh.begin(), fh.end()); };
  if (base::crc32c(std::span(fh).first(12)) != get_u32_at(fh.data() + 12)) {
    if (header_pending) return damaged(at, "record frame checksum mismatch");
    return bad_frame(at, frame_bytes(), "record frame checksum mismatch");
  }
  if ((kind_and_flags >> 16) != 0 || size > kMaxRecordPayload) {
    const std::string what = "record frame with unknown flags or size " + std::to_string(size);
    if (header_pending) return damaged(at, what);
    return bad_frame(at, frame_bytes(), what);
  }
  payload_.resize(size);
  in_->read(reinterpret_cast<char*>(payload_.data()), static_cast<std::streamsize>(size));
  const auto read = static_cast<std::size_t>(in_->gcount());
  if (read < size) {  // the file ends inside this record
    truncated_ = true;
    return std::optional<RecordKind>{};
  }
  if (base::crc32c(payload_) != payload_crc) {
    if (header_pending && !payload_.empty() && payload_.back() == std::byte{0} && zero_until_end({}))
      return fail(name_ +
                  ": truncated recording: the header record is cut off by zeros (a crash before it was "
                  "synced; allowed: a recording with a whole header)");
    if (header_pending) return damaged(at, "record payload checksum mismatch");
    std::vector<std::byte> seen = frame_bytes();
    seen.insert(seen.end(), payload_.begin(), payload_.end());
    return bad_frame(at, std::move(seen), "record payload checksum mismatch");
  }
  offset_ = at + kFrameHeaderBytes + size;
  return std::optional<RecordKind>{static_cast<RecordKind>(kind_and_flags & 0xFFFFu)};
}

Expected<std::optional<Record>> RecordingReader::next() {
  if (done_) return std::optional<Record>{};
  const std::uint64_t at = offset_;
  auto kind = read_frame(false);
  if (!kind || !*kind) {
    done_ = true;
    if (!kind) return kind.error();
    return std::optional<Record>{};
  }
  Cursor c(payload_);
  std::optional<Record> record;
  switch (**kind) {
    case RecordKind::tick: {
      TickRecord t;
      t.tick = c.u64();
      t.sample_count = c.u8();
      if (t.sample_count > kMaxRoles) c.uint(1 << 30);
      for (std::size_t i = 0; c.ok() && i < t.sample_count; ++i) {
        t.roles[i] = c.u8();
        if (t.roles[i] >= header_.roles.size()) c.uint(1 << 30);
        t.samples[i] = get_sample(c);
      }
      t.event_count = c.u8();
      if (t.event_count > kMaxEventsPerTick) c.uint(1 << 30);
      for (std::size_t i = 0; c.ok() && i < t.event_count; ++i) {
        t.events[i].code = c.u32();
        t.events[i].arg = c.u32();
        t.events[i].value = c.f64();
      }
      if (c.ok() && any_tick_ && t.tick <= last_tick_) {
        done_ = true;
        return damaged(at, "tick " + std::to_string(t.tick) + " after tick " + std::to_string(last_tick_));
      }
      any_tick_ = true;
      last_tick_ = t.tick;
      ++records_;
      record = t;
      break;
    }
    case RecordKind::state_hash: {
      StateHashRecord h;
      h.tick = c.u64();
      h.hash = c.u64();
      // A hash follows the tick it hashes; after a gap the tick itself may have been lost.
      const bool follows = gap_dropped_ > 0 ? h.tick > last_tick_ || (any_tick_ && h.tick == last_tick_)
                                            : any_tick_ && h.tick == last_tick_;
      if (c.ok() && (!follows || (any_hash_ && h.tick <= last_hash_tick_))) {
        done_ = true;
        return damaged(at, "state hash of tick " + std::to_string(h.tick) + " does not follow its tick record" +
                               (any_tick_ ? " (last tick " + std::to_string(last_tick_) + ")" : ""));
      }
      any_hash_ = true;
      last_hash_tick_ = h.tick;
      ++records_;
      record = h;
      break;
    }
    case RecordKind::gap: {
      const std::uint64_t dropped = c.u64();
      gap_dropped_ += dropped;
      record = GapRecord{dropped};
      break;
    }
    case RecordKind::end: {
      EndRecord e;
      e.records = c.u64();
      e.dropped = c.u64();
      if (c.ok() && (e.records != records_ || e.dropped < gap_dropped_)) {
        done_ = true;
        return damaged(at, "the end record counts " + std::to_string(e.records) + " records and " +
                               std::to_string(e.dropped) + " dropped, but " + std::to_string(records_) +
                               " were read and " + std::to_string(gap_dropped_) + " reported lost");
      }
      complete_ = true;
      record = e;
      break;
    }
    case RecordKind::header:
      done_ = true;
      return damaged(at, "a second header record");
    default:
      done_ = true;
      return damaged(at, "unknown record kind " + std::to_string(static_cast<unsigned>(**kind)));
  }
  if (!c.ok() || !c.at_end()) {
    done_ = true;
    return damaged(at, "malformed " + std::string(record && std::holds_alternative<TickRecord>(*record) ? "tick" : "") +
                           " record payload");
  }
  return record;
}

namespace {

Expected<Recording> read_all(Expected<RecordingReader> reader) {
  if (!reader) return reader.error();
  Recording out;
  out.header = reader->header();
  for (;;) {
    auto r = reader->next();
    if (!r) return r.error();
    if (!*r) break;
    out.records.push_back(std::move(**r));
  }
  out.truncated = reader->truncated();
  out.complete = reader->complete();
  out.tail_bytes = reader->tail_bytes();
  out.tail_endless = reader->tail_endless();
  return out;
}

}  // namespace

Expected<Recording> read_recording_bytes(std::string bytes, std::string name) {
  return read_all(RecordingReader::from_bytes(std::move(bytes), std::move(name)));
}

Expected<Recording> read_recording(const std::filesystem::path& path) { return read_all(RecordingReader::open(path)); }

}  // namespace hysim::scenarios
