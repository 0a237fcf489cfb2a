// The tick thread's protection changes only the calling thread, says what it got, and gives the
// thread back as it was; the core kept for the tick is really left out of the others' masks.
#include "engine/tick_protection.hpp"

#include <gtest/gtest.h>
#include <pthread.h>

#include <cstdlib>
#include <thread>

namespace hysim::engine {
namespace {

cpu_set_t own_affinity() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
  return set;
}

int own_policy() {
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  return policy;
}

TEST(TickProtection, TheTickCoreIsOneTheThreadMayUseAndOthersKeepOffIt) {
  std::thread([] {  // on a thread of its own: the test runner's thread is left alone
    const cpu_set_t before = own_affinity();
    const int cpu = choose_tick_cpu();
    if (CPU_COUNT(&before) < 2) {
      EXPECT_EQ(cpu, -1);
      return;
    }
    ASSERT_GE(cpu, 0);
    EXPECT_TRUE(CPU_ISSET(cpu, &before));
    {
      const KeepOffCpu off(cpu);
      EXPECT_EQ(off.cpu(), cpu);
      const cpu_set_t during = own_affinity();
      EXPECT_FALSE(CPU_ISSET(cpu, &during));
      EXPECT_EQ(CPU_COUNT(&during), CPU_COUNT(&before) - 1);
      std::thread([cpu] {  // a thread started meanwhile inherits the exclusion
        const cpu_set_t child = own_affinity();
        EXPECT_FALSE(CPU_ISSET(cpu, &child));
      })
          .join();
      {
        // The tick pins itself to the excluded core; afterwards it is back to the exclusion.
        const TickThreadProtection guard(TickProtectionOptions{.priority = 0, .cpu = cpu, .lock_memory = false});
        EXPECT_EQ(guard.pinned_cpu(), cpu);
        const cpu_set_t pinned = own_affinity();
        EXPECT_EQ(CPU_COUNT(&pinned), 1);
        EXPECT_TRUE(CPU_ISSET(cpu, &pinned));
        EXPECT_NE(guard.summary().find("pinned to CPU " + std::to_string(cpu)), std::string::npos);
      }
      const cpu_set_t unpinned = own_affinity();
      EXPECT_FALSE(CPU_ISSET(cpu, &unpinned));
    }
    const cpu_set_t after = own_affinity();
    EXPECT_TRUE(CPU_EQUAL(&before, &after));
  })
      .join();
}

TEST(TickProtection, RealTimeSchedulingIsHadOrSaidToBeMissingAndUndoneAfter) {
  std::thread([] {
    ASSERT_EQ(own_policy(), SCHED_OTHER);
    {
      const TickThreadProtection guard(TickProtectionOptions{.cpu = -1, .lock_memory = false});
      if (guard.realtime()) {
        EXPECT_EQ(own_policy(), SCHED_FIFO);
        EXPECT_NE(guard.summary().find("SCHED_FIFO priority 80"), std::string::npos) << guard.summary();
      } else {
        EXPECT_EQ(own_policy(), SCHED_OTHER);
        EXPECT_NE(guard.summary().find("without: SCHED_FIFO ("), std::string::npos) << guard.summary();
        EXPECT_NE(guard.summary().find("Real-time privileges"), std::string::npos) << guard.summary();
      }
    }
    EXPECT_EQ(own_policy(), SCHED_OTHER);
  }).join();
}

TEST(TickProtection, NothingAskedNothingChanged) {
  std::thread([] {
    const TickThreadProtection guard(TickProtectionOptions{.priority = 0, .cpu = -1, .lock_memory = false});
    EXPECT_EQ(guard.summary(), "hysim: tick thread: normal scheduling");
    EXPECT_FALSE(guard.realtime());
    EXPECT_FALSE(guard.memory_locked());
    EXPECT_EQ(guard.pinned_cpu(), -1);
  }).join();
}

TEST(TickProtection, LlvmpipeThreadsLeaveTheTickItsCoreUnlessTheUserChose) {
  std::thread([] {
    const char* saved = std::getenv("LP_NUM_THREADS");
    const std::string user = saved ? saved : "";
    setenv("LP_NUM_THREADS", "7", 1);
    EXPECT_EQ(limit_llvmpipe_threads(0), "7");  // the user's choice stands
    unsetenv("LP_NUM_THREADS");
    const cpu_set_t mine = own_affinity();
    const int cpu = choose_tick_cpu();
    const std::string set = limit_llvmpipe_threads(cpu);
    if (cpu >= 0) {
      EXPECT_EQ(set, std::to_string(CPU_COUNT(&mine) - 1));
      EXPECT_EQ(std::string(std::getenv("LP_NUM_THREADS")), set);
    }
    if (saved)
      setenv("LP_NUM_THREADS", user.c_str(), 1);
    else
      unsetenv("LP_NUM_THREADS");
  }).join();
}

}  // namespace
}  // namespace hysim::engine
