#include "engine/tick_protection.hpp"

#include <pthread.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include "engine/tick_clock.hpp"

namespace hysim::engine {

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;  // its terabytes of reserved shadow memory cannot be locked
#else
constexpr bool kAddressSanitizer = false;
#endif

int allowed_cpu_count(const cpu_set_t& set) { return CPU_COUNT(&set); }

bool process_affinity(cpu_set_t& set) {
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof set, &set) == 0;
}

// Why memory could not be locked, or "" when it was.
std::string lock_memory(bool& locked) {
  locked = false;
  if (kAddressSanitizer) return "skipped under AddressSanitizer";
  rlimit lim{};
  getrlimit(RLIMIT_MEMLOCK, &lim);
  // Under a finite limit MCL_FUTURE would make allocations fail once the limit is reached: only
  // lock with an unlimited memlock limit or as root (CAP_IPC_LOCK ignores the limit).
  if (lim.rlim_cur != RLIM_INFINITY && geteuid() != 0)
    return "memlock limit " + std::to_string(lim.rlim_cur / 1024) + " kB, needs unlimited";
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::string("mlockall: ") + std::strerror(errno);
  locked = true;
  return "";
}

}  // namespace

int choose_tick_cpu() {
  cpu_set_t set;
  if (!process_affinity(set) || allowed_cpu_count(set) < 2) return -1;
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu)
    if (CPU_ISSET(cpu, &set)) return cpu;
  return -1;
}

bool keep_thread_off_cpu(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return false;
  cpu_set_t set;
  if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) return false;
  CPU_CLR(cpu, &set);
  if (allowed_cpu_count(set) == 0) return false;
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

KeepOffCpu::KeepOffCpu(int cpu) : cpu_(cpu) {
  if (cpu < 0 || pthread_getaffinity_np(pthread_self(), sizeof old_affinity_, &old_affinity_) != 0) return;
  changed_ = keep_thread_off_cpu(cpu);
}

KeepOffCpu::~KeepOffCpu() {
  if (changed_) pthread_setaffinity_np(pthread_self(), sizeof old_affinity_, &old_affinity_);
}

std::string limit_llvmpipe_threads(int tick_cpu) {
  if (const char* set = std::getenv("LP_NUM_THREADS"); set && *set) return set;
  cpu_set_t cpus;
  if (pthread_getaffinity_np(pthread_self(), sizeof cpus, &cpus) != 0) return "";
  if (tick_cpu >= 0 && tick_cpu < CPU_SETSIZE) CPU_CLR(tick_cpu, &cpus);
  const int n = allowed_cpu_count(cpus);
  if (n < 1) return "";
  const std::string value = std::to_string(n);
  setenv("LP_NUM_THREADS", value.c_str(), 0);
  return value;
}

TickThreadProtection::TickThreadProtection(const TickProtectionOptions& o) {
  pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
  have_old_affinity_ = pthread_getaffinity_np(pthread_self(), sizeof old_affinity_, &old_affinity_) == 0;

  std::string had, lacking;
  const auto add = [](std::string& list, const std::string& item) { list += (list.empty() ? "" : "; ") + item; };
  if (o.priority > 0) {
    int error = 0;
    realtime_ = try_realtime_priority(o.priority, &error);
    if (realtime_)
      add(had, "SCHED_FIFO priority " + std::to_string(o.priority));
    else
      add(lacking, std::string("SCHED_FIFO (") + std::strerror(error) + ")");
  }
  if (o.lock_memory) {
    const std::string why = lock_memory(memory_locked_);
    if (memory_locked_)
      add(had, "memory locked");
    else
      add(lacking, "memory locking (" + why + ")");
  }
  if (o.cpu >= 0 && o.cpu < CPU_SETSIZE) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(o.cpu, &one);
    if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0) {
      pinned_cpu_ = o.cpu;
      add(had, "pinned to CPU " + std::to_string(o.cpu) + ", other threads kept off it");
    } else {
      add(lacking, "pinning to CPU " + std::to_string(o.cpu));
    }
  }
  summary_ = "hysim: tick thread: " + (had.empty() ? std::string("normal scheduling") : had);
  if (!lacking.empty()) summary_ += "; without: " + lacking + " (see docs/session.md, \"Real-time privileges\")";
}

TickThreadProtection::~TickThreadProtection() {
  if (realtime_) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
  if (pinned_cpu_ >= 0 && have_old_affinity_)
    pthread_setaffinity_np(pthread_self(), sizeof old_affinity_, &old_affinity_);
  if (memory_locked_) munlockall();
}

}  // namespace hysim::engine
