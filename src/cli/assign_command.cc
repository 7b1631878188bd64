// hpn assign --data D --habits G [--known-counts] [--tau T] --out report.json
#include <cstdio>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/inference/constrained_solvers.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/version.h"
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
  if (!ParseOptions("assign", "--data D --habits G [--known-counts] --out R", args, options, values)) {
    return 0;
  }
  const Dataset data = ReadDataset(data_path);
  const models::HabitModel habits = models::LoadHabitModel(habits_path);
  if (habits.num_operators() != data.metadata.num_operators()) {
    throw UsageError{"assign", habits_path + " knows " + std::to_string(habits.num_operators()) +
                                   " operators, " + data_path + " has " +
                                   std::to_string(data.metadata.num_operators())};
  }
  std::vector<int> truth;
  for (const Episode& e : data.episodes) truth.push_back(e.operator_id);
  if (values.count("known-counts")) {
    assignment.known_counts.assign(habits.num_operators(), 0.0);
    for (int t : truth) assignment.known_counts[t] += 1.0;
  }
  const inference::Assignment result =
      inference::AssignOperators(inference::EpisodeLogLikelihoods(habits, data), truth, assignment);
  nlohmann::json report = result.ToJson();
  report["command"] = "assign";
  report["hpn_version"] = HPN_VERSION_STRING;
  report["config"] = {{"data", data_path}, {"habits", habits_path}, {"tau", assignment.tau},
                      {"known_counts", assignment.known_counts}};
  report["truth"] = truth;
  report["num_episodes"] = static_cast<int64_t>(truth.size());
  report["chance"] = 1.0 / habits.num_operators();
  WriteJsonReport(report, out);
  if (!values.count("quiet")) {
    std::printf("assigned %zu episodes to %d operators: accuracy %.3f after label matching "
                "(chance %.3f); Ipopt %s; wrote %s\n",
                truth.size(), habits.num_operators(), result.accuracy, 1.0 / habits.num_operators(),
                result.summary.status.c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
