// A single-producer / single-consumer "newest value" slot (triple buffer): the writer never waits,
// the reader always gets the most recent complete value; no mutex, no allocation, TSan-clean.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace hysim::haptics {

//! One writer thread calls publish(), one reader thread calls read(); each owns one buffer, the
//! third is exchanged through one atomic index, so a value is never torn and never blocks.
template <class T>
class LatestSlot {
  static_assert(std::is_trivially_copyable_v<T>, "slot values are copied by value");

 public:
  LatestSlot() = default;
  explicit LatestSlot(const T& initial) { buffers_.fill(initial); }
  LatestSlot(const LatestSlot&) = delete;
  LatestSlot& operator=(const LatestSlot&) = delete;

  //! Writer side: stores value as the newest one. Wait-free.
  void publish(const T& value) noexcept {
    buffers_[back_] = value;
    // Release our buffer as "middle" (fresh) and take the old middle as the next back buffer.
    const std::uint8_t previous =
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<std::uint8_t>(previous & kIndexMask);
  }

  //! Reader side: copies the newest published value (or the initial one) into out; returns true
  //! when it is newer than what the previous read() returned. Wait-free.
  bool read(T& out) noexcept {
    bool fresh = false;
    if (middle_.load(std::memory_order_relaxed) & kFresh) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = static_cast<std::uint8_t>(previous & kIndexMask);
      fresh = true;
    }
    out = buffers_[front_];
    return fresh;
  }

  //! Reader side convenience: the newest value.
  T read() noexcept {
    T out;
    read(out);
    return out;
  }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> buffers_{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // writer-owned
  alignas(64) std::uint8_t front_ = 2;  // reader-owned
};

}  // namespace hysim::haptics
