// Lock-free single-producer single-consumer triple buffer: the haptic thread publishes a snapshot
// every tick, the render thread takes the newest one; neither blocks, allocates or tears.
#pragma once

#include <atomic>
#include <cstdint>
#include <utility>

namespace hysim::engine {

template <class T>
class TripleBuffer {
 public:
  //! All three slots start as copies of `initial` (sized at session load, never reallocated).
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}

  //! Producer: the slot to fill; call publish() when done.
  T& write_slot() { return slots_[back_]; }
  //! Producer: makes the filled slot the newest; takes the old middle slot for the next write.
  void publish() {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  //! Consumer: switches to the newest published slot if there is one; true if it changed.
  bool update() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  //! Consumer: the current snapshot (stable until the next update()).
  const T& read() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  T slots_[3];
  std::uint8_t back_ = 0;   // producer-owned
  std::uint8_t front_ = 1;  // consumer-owned
  std::atomic<std::uint8_t> middle_{2};
};

}  // namespace hysim::engine
