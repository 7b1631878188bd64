// hpn generate --world arm7 --seed S --out FILE [sizes] [--command LEVEL]
#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "hpn/dataset_io.h"
#include "hpn/models/arm7_world.h"
#include "options.h"

namespace hpn::cli {

int RunGenerate(const Args& args) {
  models::Arm7Options o;
  std::string world, out, command;
  uint64_t seed = 0;
  po::options_description options("options");
  options.add_options()
      ("world", po::value(&world)->default_value("arm7"), "world to generate (arm7)")
      ("seed", po::value(&seed)->default_value(0), "seed of every random choice")
      ("out", po::value(&out)->required(), "output file: .h5/.hdf5 (HDF5) or .csv")
      ("operators", po::value(&o.num_operators)->default_value(o.num_operators),
       "number of operators K")
      ("tasks", po::value(&o.num_tasks)->default_value(o.num_tasks), "number of tasks")
      ("episodes", po::value(&o.episodes_per_operator_task)
                       ->default_value(o.episodes_per_operator_task),
       "episodes per (operator, task) pair")
      ("steps", po::value(&o.steps_per_episode)->default_value(o.steps_per_episode),
       "steps per episode")
      ("waypoints", po::value(&o.waypoints_per_task)->default_value(o.waypoints_per_task),
       "waypoints per task")
      ("command", po::value(&command)->default_value("oracle"),
       "command level recorded as u: oracle, mid or coarse")
      ("quiet,q", "print nothing on success");
  po::variables_map values;
  if (!ParseOptions("generate", "--world arm7 --seed S --out FILE [options]", args, options,
                    values)) {
    return 0;
  }
  if (world != "arm7") {
    throw UsageError{"generate", "unknown world '" + world + "' (known: arm7)"};
  }
  o.command_level = models::ParseCommandLevel(command);
  DatasetFormatFromPath(out);  // refuse a bad extension before any work

  const auto start = std::chrono::steady_clock::now();
  const Dataset dataset = models::GenerateArm7(o, seed);
  WriteDataset(dataset, out);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!values.count("quiet")) {
    std::printf("wrote %lld transitions (%zu episodes, %d operators, %d tasks, seed %llu) "
                "to %s in %.2f s\n",
                static_cast<long long>(dataset.num_transitions()), dataset.episodes.size(),
                o.num_operators, o.num_tasks, static_cast<unsigned long long>(seed),
                out.c_str(), seconds);
  }
  return 0;
}

}  // namespace hpn::cli
