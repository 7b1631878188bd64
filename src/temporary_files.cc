#include "hpn/temporary_files.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace hpn {

namespace {

constexpr int kSlots = 64;
constexpr size_t kMaxPath = 4096;

// kFree -> kFilling (one thread copies the path in) -> kHeld (the handler may read it);
// the handler claims a held slot before it reads the path, so no thread can free and
// refill the slot under it.
enum SlotState : int { kFree = 0, kFilling = 1, kHeld = 2, kClaimed = 3 };

struct Slot {
  std::atomic<int> state{kFree};
  char path[kMaxPath];
};

// Static storage: nothing for the handler to allocate or lock.
Slot slots[kSlots];

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots' states");

// Only async-signal-safe calls: unlink, then the default action of the same signal.
void RemoveAndReRaise(int signal_number) {
  for (Slot& slot : slots) {
    int expected = kHeld;
    if (slot.state.compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel)) ::unlink(slot.path);
  }
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(signal_number, &default_action, nullptr);
  ::raise(signal_number);  // delivered (and fatal) when this handler returns
}

}  // namespace

void RemoveTemporaryFilesOnSignals() {
  struct sigaction action {};
  action.sa_handler = RemoveAndReRaise;
  sigemptyset(&action.sa_mask);
  // Either signal while the handler runs waits for it: the files are removed once.
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  for (const int signal_number : {SIGINT, SIGTERM}) {
    // A signal the process was started with ignored (SIGINT of a shell's background job)
    // stays ignored.
    struct sigaction old {};
    if (::sigaction(signal_number, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    ::sigaction(signal_number, &action, nullptr);
  }
}

namespace internal {

bool RegisterTemporaryFile(const std::string& path) {
  if (path.size() >= kMaxPath) return false;
  for (Slot& slot : slots) {
    int expected = kFree;
    if (slot.state.compare_exchange_strong(expected, kFilling, std::memory_order_acquire)) {
      std::memcpy(slot.path, path.c_str(), path.size() + 1);
      slot.state.store(kHeld, std::memory_order_release);
      return true;
    }
  }
  return false;
}

void UnregisterTemporaryFile(const std::string& path) {
  // Temporary paths are unique (pid and counter), so at most one slot holds it.
  for (Slot& slot : slots) {
    if (slot.state.load(std::memory_order_acquire) == kHeld && path == slot.path) {
      int expected = kHeld;  // a slot the handler claimed stays claimed: the process is ending
      slot.state.compare_exchange_strong(expected, kFree, std::memory_order_acq_rel);
      return;
    }
  }
}

}  // namespace internal

}  // namespace hpn
