#include "scenarios/recording_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace hysim::scenarios {

Expected<std::unique_ptr<RecordingWriter>> RecordingWriter::open(const std::filesystem::path& path,
                                                                 const RecordingHeader& header, WriterOptions options) {
  const std::string name = path.string();
  if (header.roles.size() > kMaxRoles)
    return fail(name + ": " + std::to_string(header.roles.size()) + " device roles (allowed: at most " +
                std::to_string(kMaxRoles) + ")");
  if (header.case_text.size() + header.build_version.size() + header.case_file.size() + 1024 > kMaxRecordPayload)
    return fail(name + ": case text too large for a recording header (allowed: at most " +
                std::to_string(kMaxRecordPayload - 1024) + " bytes)");
  const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return fail(name + ": cannot create recording: " + std::strerror(errno));
  std::unique_ptr<RecordingWriter> writer(new RecordingWriter(fd, name, options));
  std::vector<std::byte> bytes;
  encode_prologue_and_header(header, bytes);
  if (!writer->write_all(bytes)) {
    const std::string error = writer->error_;
    writer->closed_ = true;
    ::close(writer->fd_);
    writer->fd_ = -1;
    return fail(error);
  }
  writer->thread_ = std::thread([w = writer.get()] { w->run(); });
  return writer;
}

RecordingWriter::RecordingWriter(int fd, std::string name, WriterOptions options)
    : fd_(fd), name_(std::move(name)), options_(options), ring_(options.ring_capacity) {}

RecordingWriter::~RecordingWriter() { (void)close(); }

bool RecordingWriter::push_slot(Slot& slot) noexcept {
  slot.dropped_before = pending_drops_;
  if (ring_.try_push(slot)) {
    pending_drops_ = 0;
    return true;
  }
  ++pending_drops_;
  dropped_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool RecordingWriter::push(const TickRecord& record) noexcept {
  scratch_.kind = 0;
  scratch_.tick = record;
  return push_slot(scratch_);
}

bool RecordingWriter::push(const StateHashRecord& record) noexcept {
  scratch_.kind = 1;
  scratch_.hash = record;
  return push_slot(scratch_);
}

bool RecordingWriter::write_all(const std::vector<std::byte>& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (error_.empty()) error_ = name_ + ": writing the recording failed: " + std::strerror(errno);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void RecordingWriter::run() {
  using Clock = std::chrono::steady_clock;
  std::vector<std::byte> buffer;
  buffer.reserve(1 << 20);
  Slot slot;
  auto last_sync = Clock::now();
  bool unsynced = false;
  for (;;) {
    // Read the flag before draining, so that everything pushed before close() is written.
    const bool stopping = stop_.load(std::memory_order_acquire);
    buffer.clear();
    std::uint64_t popped = 0;
    while (ring_.try_pop(slot)) {
      if (slot.dropped_before > 0) encode_record(GapRecord{slot.dropped_before}, buffer);
      if (slot.kind == 0)
        encode_record(slot.tick, buffer);
      else
        encode_record(slot.hash, buffer);
      ++popped;
      if (buffer.size() > (1u << 20)) break;
    }
    if (!buffer.empty()) {
      if (error_.empty() && write_all(buffer)) {
        written_ += popped;
        unsynced = true;
      } else {
        dropped_.fetch_add(popped, std::memory_order_relaxed);
      }
    }
    if (unsynced && (stopping || Clock::now() - last_sync >= options_.flush_interval)) {
      ::fdatasync(fd_);
      last_sync = Clock::now();
      unsynced = false;
    }
    if (stopping && popped == 0) break;
    if (popped == 0) std::this_thread::sleep_for(options_.poll_interval);
  }
}

Status RecordingWriter::close() {
  if (closed_) return error_.empty() ? Status::ok() : Status(fail(error_));
  closed_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  // Drops the tick made after its last record got through are counted in the end record.
  std::vector<std::byte> bytes;
  if (pending_drops_ > 0) encode_record(GapRecord{pending_drops_}, bytes);
  encode_record(EndRecord{written_, dropped()}, bytes);
  if (error_.empty()) write_all(bytes);
  if (::fdatasync(fd_) != 0 && error_.empty() && errno != EINVAL)
    error_ = name_ + ": syncing the recording failed: " + std::strerror(errno);
  if (::close(fd_) != 0 && error_.empty()) error_ = name_ + ": closing the recording failed: " + std::strerror(errno);
  fd_ = -1;
  return error_.empty() ? Status::ok() : Status(fail(error_));
}

}  // namespace hysim::scenarios
