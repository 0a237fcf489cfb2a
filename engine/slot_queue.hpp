// A bounded single-producer single-consumer queue of slots built once as copies of a prototype
// (e.g. a Snapshot whose position buffer is sized at load): the producer fills a slot in place and
// commits it, the consumer reads the oldest in place and releases it. After construction nothing
// allocates, locks or blocks; a full queue refuses the claim and the producer decides what to do.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

namespace hysim::engine {

template <class T>
class SlotQueue {
 public:
  //! capacity >= 1 slots, each a copy of prototype.
  SlotQueue(const T& prototype, std::size_t capacity) : slots_(capacity < 1 ? 1 : capacity, prototype) {}

  std::size_t capacity() const { return slots_.size(); }

  //! Producer: the slot to fill next, or nullptr when every slot is taken.
  T* claim() noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == slots_.size()) return nullptr;
    return &slots_[head % slots_.size()];
  }
  //! Producer: makes the claimed slot visible to the consumer.
  void commit() noexcept { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

  //! Consumer: the oldest committed slot, or nullptr when there is none.
  const T* front() const noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return &slots_[tail % slots_.size()];
  }
  //! Consumer: gives the front slot back to the producer.
  void release() noexcept { tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

 private:
  static constexpr std::size_t kLine = 64;  // [bytes] keeps producer and consumer indices apart
  std::vector<T> slots_;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // written by the producer
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
};

}  // namespace hysim::engine
