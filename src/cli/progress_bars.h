// Progress of a study on stderr: one bar per task the study names ("train f", "score"),
// each finished when the next task starts. Off with --quiet.
#ifndef HPN_SRC_CLI_PROGRESS_BARS_H_
#define HPN_SRC_CLI_PROGRESS_BARS_H_

#include <memory>
#include <string>
#include <string_view>

#include "hpn/progress.h"
#include "hpn/studies/study_context.h"

namespace hpn::cli {

class ProgressBars {
 public:
  explicit ProgressBars(bool enabled) : enabled_(enabled) {}

  // A context for `command` whose progress draws these bars; it must not outlive them.
  studies::StudyContext Context(std::string command) {
    return {std::move(command), [this](std::string_view task, int64_t done, int64_t total) { Update(task, done, total); }};
  }

  void Update(std::string_view task, int64_t done, int64_t total) {
    if (!enabled_) return;
    if (!bar_ || task != task_) {
      bar_.reset();  // finishes the previous task's line
      task_ = std::string(task);
      bar_ = std::make_unique<ProgressBar>(task_, total, true);
    }
    bar_->Update(done);
  }

 private:
  bool enabled_;
  std::string task_;
  std::unique_ptr<ProgressBar> bar_;
};

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_PROGRESS_BARS_H_
