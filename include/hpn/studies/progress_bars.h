// hpn/studies/progress_bars.h: a front end's progress of a study on stderr (the hpn
// tool's, the Python module's): one bar per task the study names ("train f", "score"),
// each finished when the next task starts. Off with --quiet (quiet=True).
//
//   ProgressBars bars(!quiet);
//   ScoreOverSeeds(models, test, options, seeds, {}, bars.Context("score"));
#ifndef HPN_STUDIES_PROGRESS_BARS_H_
#define HPN_STUDIES_PROGRESS_BARS_H_

#include <memory>
#include <string>
#include <string_view>

#include "hpn/progress.h"
#include "hpn/studies/study_context.h"

namespace hpn::studies {

class ProgressBars {
 public:
  explicit ProgressBars(bool enabled) : enabled_(enabled) {}

  // A context for `command` whose progress draws these bars; it must not outlive them.
  // Its seeded runs spread over the job's ranks (one process unless under hpn-mpi).
  StudyContext Context(std::string command) {
    return {std::move(command), [this](std::string_view task, int64_t done, int64_t total) { Update(task, done, total); },
            &CurrentRanks()};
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

}  // namespace hpn::studies

#endif  // HPN_STUDIES_PROGRESS_BARS_H_
