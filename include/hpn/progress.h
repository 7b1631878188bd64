// hpn/progress.h: a one-line progress bar for long work, on stderr.
//
// Drawn only when enabled and stderr is a terminal (so logs and CI output stay clean);
// the CLI disables it with --quiet.
//
//   hpn::ProgressBar bar("train f", epochs, !quiet);
//   bar.Update(epoch, "loss 0.0012  val 0.0011");   // "train f [=====>   ] 12/60 ... ETA 0:42"
//   bar.Finish();
#ifndef HPN_PROGRESS_H_
#define HPN_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <string>

namespace hpn {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  bool enabled() const { return enabled_; }
  // `done` of `total` units finished; `status` is shown after the counts.
  void Update(int64_t done, const std::string& status = "");
  // Ends the line (also done by the destructor).
  void Finish();

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hpn

#endif  // HPN_PROGRESS_H_
