#include "hpn/threads.h"

#include <charconv>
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

int ParseThreadCount(std::string_view text, std::string_view what) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < 1 || value > 4096) {
    hpn::internal::ThrowInvalidArgument("ParseThreadCount", what,
                                        "is '" + std::string(text) + "', but must be a positive integer.");
  }
  return value;
}

int DefaultThreadCount() {
  const char* text = std::getenv("HPN_NUM_THREADS");
  if (text == nullptr || *text == '\0') return HardwareThreads();
  return ParseThreadCount(text, "HPN_NUM_THREADS");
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
