#include "hpn/threads.h"

#include <cstdlib>
#include <string>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "hpn/internal/check.h"

namespace hpn {

struct ThreadLimit::Control {
  explicit Control(size_t threads) : control(tbb::global_control::max_allowed_parallelism, threads) {}
  tbb::global_control control;
};

int HardwareThreads() { return tbb::info::default_concurrency(); }

int DefaultThreadCount() {
  const char* text = std::getenv("HPN_NUM_THREADS");
  if (text == nullptr || *text == '\0') return HardwareThreads();
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 1 || value > 4096) {
    hpn::internal::ThrowInvalidArgument("DefaultThreadCount", "HPN_NUM_THREADS",
                                        std::string("is '") + text +
                                            "', but must be a positive integer (or unset, for all cores).");
  }
  return static_cast<int>(value);
}

int CurrentThreadCount() {
  return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

ThreadLimit::ThreadLimit(int threads) : threads_(threads) {
  hpn::internal::CheckPositive("ThreadLimit", "threads", threads);
  control_ = std::make_unique<Control>(static_cast<size_t>(threads));
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace hpn
