// hpn/studies/study_context.h: what a front end (the hpn tool, a notebook, a user's own
// program) hands every study: the name it was run under, for the report, and a place to
// show progress. Studies print nothing themselves.
//
//   StudyContext context{"score", [&](std::string_view task, int64_t done, int64_t total) { ... }};
#ifndef HPN_STUDIES_STUDY_CONTEXT_H_
#define HPN_STUDIES_STUDY_CONTEXT_H_

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "hpn/job_ranks.h"

namespace hpn::studies {

struct StudyContext {
  std::string command;  // stamped into the report: "score", "demo", "notebook reverse_scoring", ...
  // `done` of `total` units of `task` finished ("train f", "score"); may be empty.
  std::function<void(std::string_view task, int64_t done, int64_t total)> progress;
  // MPI ranks to spread the study's seeded runs over (hpn-mpi's commands set it;
  // RepeatOverSeeds): the report does not depend on their number. Null: this process.
  const JobRanks* ranks = nullptr;

  void Progress(std::string_view task, int64_t done, int64_t total) const {
    if (progress) progress(task, done, total);
  }
};

}  // namespace hpn::studies

#endif  // HPN_STUDIES_STUDY_CONTEXT_H_
