// hpn assign --data D --habits G [--known-counts] [--tau T] --out report.json
// (RunAssignmentStudy): soft operator weights per episode with Ipopt.
#include <cstdio>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/studies/past_studies.h"
#include "options.h"

namespace hpn::cli {

int RunAssign(const Args& args) {
  std::string data_path, habits_path, out;
  inference::AssignmentOptions assignment;
  po::options_description options("options");
  options.add_options()
      ("data", po::value(&data_path)->required(), "episodes to assign (.h5 or .csv)")
      ("habits", po::value(&habits_path)->required(), "per-operator habit models")
      ("known-counts", "constrain the episodes per operator to the data's true counts")
      ("tau", po::value(&assignment.tau)->default_value(assignment.tau), "entropy weight")
      ("out", po::value(&out)->required(), "report to write (JSON)")
      ("quiet,q", "print nothing on success");
  po::variables_map values;
  if (!ParseOptions("assign", "--data D --habits G [--known-counts] --out R", args, options, values)) return 0;
  const Dataset data = ReadDataset(data_path);
  const models::HabitModel habits = models::LoadHabitModel(habits_path);
  if (habits.num_operators() != data.metadata.num_operators()) {
    throw UsageError{"assign", habits_path + " knows " + std::to_string(habits.num_operators()) + " operators, " +
                                   data_path + " has " + std::to_string(data.metadata.num_operators())};
  }
  nlohmann::json report = studies::RunAssignmentStudy(habits, data, assignment, values.count("known-counts") > 0,
                                                      {"assign", nullptr});
  report["config"]["data"] = data_path;
  report["config"]["habits"] = habits_path;
  WriteJsonReport(report, out);
  if (!values.count("quiet")) {
    std::printf("assigned %lld episodes to %d operators: accuracy %.3f after label matching (chance %.3f); "
                "Ipopt %s; wrote %s\n",
                static_cast<long long>(report["num_episodes"].get<int64_t>()), habits.num_operators(),
                report["accuracy"].get<double>(), report["chance"].get<double>(),
                report["ipopt"]["message"].get<std::string>().c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
