// The progress display: which style a stderr gets, and that a log never sees escapes.
#include "hpn/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace hpn {
namespace {

using Style = ProgressBar::Style;

TEST(ProgressStyle, TerminalWithCursorControlGetsTheBar) {
  EXPECT_EQ(ProgressBar::StyleFor(true, true, "xterm-256color"), Style::kTerminal);
  EXPECT_EQ(ProgressBar::StyleFor(true, true, nullptr), Style::kTerminal);
}

TEST(ProgressStyle, LogsAndDumbTerminalsGetPlainLines) {
  EXPECT_EQ(ProgressBar::StyleFor(true, false, "xterm"), Style::kLog);
  EXPECT_EQ(ProgressBar::StyleFor(true, true, "dumb"), Style::kLog);
}

TEST(ProgressStyle, QuietIsOffEverywhere) {
  EXPECT_EQ(ProgressBar::StyleFor(false, true, "xterm"), Style::kOff);
  EXPECT_EQ(ProgressBar::StyleFor(false, false, nullptr), Style::kOff);
}

// What a ProgressBar of `style` writes to stderr for `updates` updates.
std::string StderrOf(Style style, int updates, double log_interval) {
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  std::FILE* capture = std::tmpfile();
  ::dup2(::fileno(capture), STDERR_FILENO);
  {
    ProgressBar bar("train f", updates, style, log_interval);
    for (int i = 1; i <= updates; ++i) bar.Update(i, "loss 0.5");
  }
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::string text;
  std::rewind(capture);
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, capture)) text.append(buffer, n);
  std::fclose(capture);
  return text;
}

TEST(ProgressBar, LogStyleWritesPlainLinesAndADoneLine) {
  const std::string text = StderrOf(Style::kLog, 3, 0.0);  // interval 0: every update logs
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_NE(text.find("train f: 1/3"), std::string::npos) << text;
  EXPECT_NE(text.find("train f: done, 3/3"), std::string::npos) << text;
  EXPECT_NE(text.find("loss 0.5"), std::string::npos) << text;
}

TEST(ProgressBar, LogStyleHoldsBackUpdatesWithinTheInterval) {
  const std::string text = StderrOf(Style::kLog, 100, 3600.0);
  // Only the closing line: the interval never passed.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_NE(text.find("train f: done, 100/100"), std::string::npos) << text;
}

TEST(ProgressBar, TerminalStyleRedrawsOneLine) {
  const std::string text = StderrOf(Style::kTerminal, 3, 5.0);
  EXPECT_NE(text.find("\r"), std::string::npos);
  EXPECT_NE(text.find("3/3"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;  // only the final newline
}

TEST(ProgressBar, OffWritesNothing) { EXPECT_EQ(StderrOf(Style::kOff, 3, 0.0), ""); }

}  // namespace
}  // namespace hpn
