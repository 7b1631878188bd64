// hpn/threads.h: how many threads hpn's parallel work may use.
//
// Every parallel loop of hpn runs on oneTBB's pool. A ThreadLimit caps that pool for its
// lifetime; the tool makes one from --threads (or HPN_NUM_THREADS) for each command.
// No result depends on the count: parallel work is cut into pieces fixed by the problem
// (chunks of trials, column blocks of a minibatch, one habit network per operator) and
// combined in a fixed order, so 1 thread and 16 write the same bytes.
//
//   hpn::ThreadLimit limit(hpn::DefaultThreadCount());   // HPN_NUM_THREADS, else all cores
//   ... every parallel loop now uses at most limit.threads() threads ...
#ifndef HPN_THREADS_H_
#define HPN_THREADS_H_

#include <memory>
#include <string_view>

namespace hpn {

// The machine's hardware threads (as oneTBB sees them, so a CPU affinity mask counts).
int HardwareThreads();

// A thread count as typed ("2"): a positive integer up to 4096. Throws
// hpn::InvalidArgument naming `what` (a flag or variable) for anything else.
int ParseThreadCount(std::string_view text, std::string_view what);

// HPN_NUM_THREADS when set, else HardwareThreads(). Throws hpn::InvalidArgument naming
// the variable when it is set but not a positive integer.
int DefaultThreadCount();

// The cap in force now (the smallest live ThreadLimit's, else HardwareThreads()).
int CurrentThreadCount();

class ThreadLimit {
 public:
  // Throws hpn::DomainError for threads < 1.
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

  int threads() const { return threads_; }

 private:
  struct Control;
  int threads_;
  std::unique_ptr<Control> control_;
};

}  // namespace hpn

#endif  // HPN_THREADS_H_
