#include "haptics/latest_slot.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "haptics/sample.hpp"

namespace hysim::haptics {
namespace {

TEST(LatestSlot, ReaderSeesInitialThenNewestValue) {
  LatestSlot<int> slot(7);
  int v = 0;
  EXPECT_FALSE(slot.read(v));
  EXPECT_EQ(v, 7);
  slot.publish(1);
  slot.publish(2);
  slot.publish(3);
  EXPECT_TRUE(slot.read(v));
  EXPECT_EQ(v, 3);  // older values are overwritten, never queued
  EXPECT_FALSE(slot.read(v));
  EXPECT_EQ(v, 3);
  slot.publish(4);
  EXPECT_EQ(slot.read(), 4);
}

TEST(LatestSlot, ConcurrentReaderNeverSeesATornOrOlderSample) {
  // A writer thread publishes samples whose fields all derive from the sequence number; the reader
  // checks every copy is consistent and never goes back in time. TSan checks the memory ordering.
  LatestSlot<DeviceSample> slot;
  std::atomic<bool> done{false};
  constexpr std::uint64_t kCount = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) {
      DeviceSample s;
      s.sequence = i;
      const double x = static_cast<double>(i);
      s.position_m = {x, -x, 2 * x};
      s.orientation_wxyz = {x, x, x, x};
      s.buttons = static_cast<std::uint32_t>(i);
      slot.publish(s);
    }
    done.store(true);
  });
  std::uint64_t last = 0, reads = 0;
  bool consistent = true, monotonic = true;
  while (!done.load() || last < kCount) {
    const DeviceSample s = slot.read();
    ++reads;
    const double x = static_cast<double>(s.sequence);
    consistent = consistent && s.position_m[1] == -x && s.position_m[2] == 2 * x && s.orientation_wxyz[3] == x &&
                 s.buttons == static_cast<std::uint32_t>(s.sequence);
    monotonic = monotonic && s.sequence >= last;
    last = s.sequence;
    if (done.load() && last == kCount) break;
  }
  writer.join();
  EXPECT_TRUE(consistent);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(last, kCount);
  EXPECT_GT(reads, 0u);
}

}  // namespace
}  // namespace hysim::haptics
