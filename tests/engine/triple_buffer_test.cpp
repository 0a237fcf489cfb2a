#include "engine/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <thread>

namespace hysim::engine {
namespace {

using Snapshot = std::array<std::uint64_t, 64>;

TEST(TripleBuffer, ConsumerSeesNewestPublished) {
  TripleBuffer<int> buffer(0);
  EXPECT_FALSE(buffer.update());
  buffer.write_slot() = 1;
  buffer.publish();
  buffer.write_slot() = 2;
  buffer.publish();
  EXPECT_TRUE(buffer.update());
  EXPECT_EQ(buffer.read(), 2);
  EXPECT_FALSE(buffer.update());
  EXPECT_EQ(buffer.read(), 2);
}

TEST(TripleBuffer, NoTearingAndMonotonicAcrossThreads) {
  TripleBuffer<Snapshot> buffer(Snapshot{});
  constexpr std::uint64_t kFrames = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kFrames; ++i) {
      buffer.write_slot().fill(i);
      buffer.publish();
    }
  });
  std::uint64_t last = 0, seen = 0;
  while (last < kFrames) {
    if (!buffer.update()) continue;
    const Snapshot& s = buffer.read();
    for (const auto v : s) ASSERT_EQ(v, s[0]) << "torn snapshot";
    ASSERT_GE(s[0], last);
    last = s[0];
    ++seen;
  }
  producer.join();
  EXPECT_EQ(last, kFrames);
  EXPECT_GT(seen, 0u);
}

}  // namespace
}  // namespace hysim::engine
