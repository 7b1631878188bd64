#include "hpn/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace hpn {

namespace {

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string Clock(double seconds) {
  const int s = static_cast<int>(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof text, "%d:%02d:%02d", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%d:%02d", s / 60, s % 60);
  }
  return text;
}

int TerminalWidth() {
  struct winsize w;
  if (::ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 80;
}

}  // namespace

ProgressBar::Style ProgressBar::StyleFor(bool enabled, bool is_terminal, const char* term) {
  if (!enabled) return Style::kOff;
  const bool cursor_control = is_terminal && !(term != nullptr && std::strcmp(term, "dumb") == 0);
  return cursor_control ? Style::kTerminal : Style::kLog;
}

ProgressBar::ProgressBar(std::string label, int64_t total, bool enabled)
    : ProgressBar(std::move(label), total, StyleFor(enabled, ::isatty(STDERR_FILENO), std::getenv("TERM"))) {}

ProgressBar::ProgressBar(std::string label, int64_t total, Style style, double log_interval_seconds)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 1)),
      style_(style),
      log_interval_(log_interval_seconds),
      start_(std::chrono::steady_clock::now()),
      last_log_(start_) {}

ProgressBar::~ProgressBar() { Finish(); }

std::string ProgressBar::Counts(int64_t done, const std::string& status) const {
  const double elapsed = Seconds(std::chrono::steady_clock::now() - start_);
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  char text[160];
  std::snprintf(text, sizeof text, "%lld/%lld, %.3g/s, %s elapsed, ETA %s", static_cast<long long>(done),
                static_cast<long long>(total_), rate, Clock(elapsed).c_str(), Clock(eta).c_str());
  return status.empty() ? text : std::string(text) + ", " + status;
}

void ProgressBar::Update(int64_t done, const std::string& status) {
  if (style_ == Style::kOff || finished_) return;
  last_done_ = done;
  last_status_ = status;
  if (style_ == Style::kLog) {
    const auto now = std::chrono::steady_clock::now();
    if (Seconds(now - last_log_) < log_interval_) return;
    last_log_ = now;
    std::fprintf(stderr, "%s: %s\n", label_.c_str(), Counts(done, status).c_str());
    std::fflush(stderr);
    return;
  }
  const double fraction = std::clamp(static_cast<double>(done) / total_, 0.0, 1.0);
  const std::string counts = Counts(done, status);
  // label [bar] counts, cut to the terminal's width so the line never wraps.
  const int width = TerminalWidth() - 1;
  const int bar_width = std::clamp(width - static_cast<int>(label_.size() + counts.size()) - 4, 0, 24);
  std::string line = label_;
  if (bar_width > 2) {
    std::string bar(bar_width, ' ');
    const int filled = static_cast<int>(fraction * bar_width);
    std::fill(bar.begin(), bar.begin() + filled, '=');
    if (filled < bar_width) bar[filled] = '>';
    line += " [" + bar + "]";
  }
  line += " " + counts;
  if (static_cast<int>(line.size()) > width) line.resize(std::max(width, 0));
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
}

void ProgressBar::Finish() {
  if (style_ == Style::kOff || finished_) return;
  finished_ = true;
  if (style_ == Style::kLog) {
    std::fprintf(stderr, "%s: done, %s\n", label_.c_str(), Counts(last_done_, last_status_).c_str());
  } else {
    std::fprintf(stderr, "\n");
  }
  std::fflush(stderr);
}

}  // namespace hpn
