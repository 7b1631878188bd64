// hpn assign --data D --habits G [--known-counts] [--tau T] --out report.json
// (RunAssignmentStudy): soft operator weights per episode with Ipopt.
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/report.h"
#include "hpn/studies/past_studies.h"
#include "model_flags.h"

namespace hpn::cli {

int RunAssign(const Args& args) {
  std::string data_path, habits_path, out;
  inference::AssignmentOptions assignment;
  Flags flags("assign", "--data D --habits G [--known-counts] --out R");
  flags.Required("data", &data_path, "episodes to assign (.h5 or .csv)")
      .Required("habits", &habits_path, "per-operator habit models")
      .Switch("known-counts", "constrain the episodes per operator to the data's true counts")
      .Add("tau", &assignment.tau, "entropy weight")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "print nothing on success");
  if (!flags.Parse(args)) return 0;
  flags.Check([&] { hpn::internal::CheckPositive("assign", "tau", assignment.tau); });
  flags.CheckOutput("out", out);
  const Dataset data = ReadDatasetFlag(flags, "data", data_path);
  const models::HabitModel habits = LoadHabitsFlag(flags, "habits", habits_path, HabitKind::kPerOperator);
  CheckFits(flags, habits, "habits", data.metadata, "data");
  const studies::AssignmentStudy study =
      studies::RunAssignmentStudy(habits, data, assignment, flags.Given("known-counts"), {"assign", nullptr});
  nlohmann::json report = study.report;
  report["config"]["data"] = data_path;
  report["config"]["habits"] = habits_path;
  WriteJsonReport(report, out);
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out),
                 "assigned %lld episodes to %d operators: accuracy %s after label matching (chance %s); Ipopt %s; "
                 "wrote %s\n",
                 static_cast<long long>(study.num_episodes()), habits.num_operators(),
                 Figure(study.assignment.accuracy).c_str(), Figure(study.operator_id_chance).c_str(),
                 study.assignment.summary.message.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
