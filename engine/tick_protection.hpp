// Protection of the 1 kHz tick thread where the system allows it: real-time scheduling
// (SCHED_FIFO at kTickPriority), memory locked (mlockall), the thread pinned to one core with the
// session's other threads kept off it, and Mesa's llvmpipe left one thread per remaining core.
// Whatever cannot be had is said in one line, with what a user can do about it (docs/session.md,
// "Real-time privileges").
#pragma once

#include <sched.h>

#include <string>

namespace hysim::engine {

//! SCHED_FIFO priority of the tick thread (1..99): above interrupt threads of a PREEMPT_RT kernel
//! (50) and below the kernel's own watchdogs (99).
inline constexpr int kTickPriority = 80;

//! The core the tick thread takes: the highest-numbered CPU the calling thread may run on when it
//! may run on two or more; -1 otherwise (nothing is pinned on one core).
int choose_tick_cpu();

//! Keeps the calling thread off `cpu`: true when set (false when cpu < 0, nothing else is allowed,
//! or the system refuses). Threads the caller creates afterwards inherit it.
bool keep_thread_off_cpu(int cpu);

//! Keeps the calling thread off a core while alive (and every thread it starts meanwhile, which
//! inherit it); restores its affinity when destroyed. cpu < 0: changes nothing.
class KeepOffCpu {
 public:
  explicit KeepOffCpu(int cpu);
  ~KeepOffCpu();
  KeepOffCpu(const KeepOffCpu&) = delete;
  KeepOffCpu& operator=(const KeepOffCpu&) = delete;
  //! The core kept free (the tick's), or -1.
  int cpu() const { return cpu_; }

 private:
  int cpu_ = -1;
  bool changed_ = false;
  cpu_set_t old_affinity_{};
};

//! Sets LP_NUM_THREADS (Mesa llvmpipe's rasteriser threads) to the number of CPUs the calling
//! thread may use other than tick_cpu, unless the user set it or that number is 0; call before GL
//! is initialised. Returns the value in force ("" if none).
std::string limit_llvmpipe_threads(int tick_cpu);

struct TickProtectionOptions {
  int priority = kTickPriority;  //!< SCHED_FIFO priority; <= 0: keep the normal scheduler
  int cpu = -1;                  //!< core to pin to; < 0: not pinned
  bool lock_memory = true;       //!< mlockall(MCL_CURRENT | MCL_FUTURE)
};

//! Protects the calling thread while alive; each measure as far as the system permits. The
//! destructor restores the thread's scheduling and affinity, and unlocks memory it locked.
class TickThreadProtection {
 public:
  explicit TickThreadProtection(const TickProtectionOptions& options);
  ~TickThreadProtection();
  TickThreadProtection(const TickThreadProtection&) = delete;
  TickThreadProtection& operator=(const TickThreadProtection&) = delete;

  bool realtime() const { return realtime_; }
  bool memory_locked() const { return memory_locked_; }
  int pinned_cpu() const { return pinned_cpu_; }
  //! One line (no newline) saying what was had and, for what was not, why and where to read more.
  const std::string& summary() const { return summary_; }

 private:
  bool realtime_ = false, memory_locked_ = false;
  int pinned_cpu_ = -1;
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  cpu_set_t old_affinity_{};
  bool have_old_affinity_ = false;
  std::string summary_;
};

}  // namespace hysim::engine
