// hpn/progress.h: progress of long work, on stderr.
//
// On a terminal: a one-line bar redrawn in place, fitted to the terminal's width. In a
// log (stderr not a terminal, e.g. a cluster job or CI) or on a terminal without cursor
// control (TERM=dumb): one plain line every few seconds and one at the end, with done /
// total, the rate, the elapsed time and the ETA, and no escape codes. The CLI turns both
// off with --quiet.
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
  enum class Style { kOff, kTerminal, kLog };

  // The style from the environment: kTerminal for a terminal with cursor control, kLog
  // otherwise; kOff when not enabled.
  ProgressBar(std::string label, int64_t total, bool enabled);
  ProgressBar(std::string label, int64_t total, Style style, double log_interval_seconds = 5.0);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  Style style() const { return style_; }
  bool enabled() const { return style_ != Style::kOff; }
  // `done` of `total` units finished; `status` is shown after the counts.
  void Update(int64_t done, const std::string& status = "");
  // Ends the line, or writes the last log line (also done by the destructor).
  void Finish();

  // kTerminal, kLog or kOff for a stderr that is / is not a terminal and a TERM.
  static Style StyleFor(bool enabled, bool is_terminal, const char* term);

 private:
  std::string Counts(int64_t done, const std::string& status) const;

  std::string label_;
  int64_t total_;
  Style style_;
  double log_interval_;
  bool finished_ = false;
  int64_t last_done_ = 0;
  std::string last_status_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_log_;
};

}  // namespace hpn

#endif  // HPN_PROGRESS_H_
