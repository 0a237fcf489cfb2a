// The background writer of a recording: the tick pushes records into a preallocated lock-free
// ring (never allocating, locking or blocking; a full ring drops and counts), a writer thread
// encodes and appends them to the file and syncs it to disk at least every flush interval.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "base/expected.hpp"
#include "scenarios/recording.hpp"
#include "scenarios/spsc_ring.hpp"

namespace hysim::scenarios {

struct WriterOptions {
  std::size_t ring_capacity = 4096;               //!< records buffered (4 s of ticks at 1 kHz)
  std::chrono::milliseconds poll_interval{5};     //!< the writer wakes this often to drain the ring
  std::chrono::milliseconds flush_interval{100};  //!< data reaches the disk (fdatasync) this often
};

class RecordingWriter {
 public:
  //! Creates (truncates) the file, writes prologue and header, starts the writer thread.
  static Expected<std::unique_ptr<RecordingWriter>> open(const std::filesystem::path& path,
                                                         const RecordingHeader& header, WriterOptions options = {});
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  //! Tick thread only. Never blocks or allocates; false (and counted) when the ring is full.
  bool push(const TickRecord& record) noexcept;
  bool push(const StateHashRecord& record) noexcept;

  //! Drains the ring, writes the end record, syncs and closes; the first write error, if any.
  Status close();

  //! Records lost because the ring was full or the file failed (any thread).
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  struct Slot {
    std::uint8_t kind = 0;  // 0 tick, 1 state hash
    std::uint64_t dropped_before = 0;
    TickRecord tick;
    StateHashRecord hash;
  };

  RecordingWriter(int fd, std::string name, WriterOptions options);
  bool push_slot(Slot& slot) noexcept;
  void run();
  bool write_all(const std::vector<std::byte>& bytes);

  int fd_ = -1;
  std::string name_;
  WriterOptions options_;
  SpscRing<Slot> ring_;
  Slot scratch_;                     // the tick's slot being filled (producer only)
  std::uint64_t pending_drops_ = 0;  // producer only: drops since the last record that got through
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::uint64_t written_ = 0;  // writer thread only
  std::string error_;          // writer thread only; read after join
  std::thread thread_;
  bool closed_ = false;
};

}  // namespace hysim::scenarios
