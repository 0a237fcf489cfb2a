// A bounded single-producer single-consumer queue: the 1 kHz tick pushes, the writer thread pops.
// Storage is allocated once at construction; push and pop never allocate, lock or block.
#pragma once

#include <atomic>
#include <cstddef>
#include <new>
#include <type_traits>
#include <vector>

namespace hysim::scenarios {

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "slots are copied by value across threads");

 public:
  //! Holds up to `capacity` items (rounded up to a power of two, at least 2).
  explicit SpscRing(std::size_t capacity) {
    std::size_t n = 2;
    while (n < capacity) n *= 2;
    slots_.resize(n);
    mask_ = n - 1;
  }

  std::size_t capacity() const { return slots_.size(); }

  //! Producer only. False when full (the item is not stored).
  bool try_push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ == slots_.size()) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ == slots_.size()) return false;
    }
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  //! Consumer only. False when empty.
  bool try_pop(T& item) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    item = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

 private:
  static constexpr std::size_t kLine = 64;  // [bytes] keeps producer and consumer indices apart
  std::vector<T> slots_;
  std::size_t mask_ = 0;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // written by the producer
  std::size_t cached_tail_ = 0;                      // producer's last view of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // written by the consumer
  std::size_t cached_head_ = 0;                      // consumer's last view of head_
};

}  // namespace hysim::scenarios
