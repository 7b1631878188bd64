// hpn generate --world arm7 --seed S --out FILE [sizes] [--command LEVEL]
#include <chrono>
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/models/arm7_world.h"

namespace hpn::cli {

int RunGenerate(const Args& args) {
  models::Arm7Options o;
  std::string world = "arm7", out, command = "oracle";
  uint64_t seed = 0;
  Flags flags("generate", "--world arm7 --seed S --out FILE [options]");
  flags.Add("world", &world, "world to generate (arm7)")
      .Add("seed", &seed, "seed of every random choice")
      .Required("out", &out, "output file: .h5/.hdf5 (HDF5) or .csv; - writes CSV to standard output")
      .Add("operators", &o.num_operators, "number of operators K", "num_operators")
      .Add("tasks", &o.num_tasks, "number of tasks", "num_tasks")
      .Add("episodes", &o.episodes_per_operator_task, "episodes per (operator, task) pair", "episodes_per_operator_task")
      .Add("steps", &o.steps_per_episode, "steps per episode", "steps_per_episode")
      .Add("waypoints", &o.waypoints_per_task, "waypoints per task", "waypoints_per_task")
      .Add("command", &command, "command level recorded as u: oracle, mid or coarse", "command level")
      .Switch("quiet,q", "print nothing on success");
  if (!flags.Parse(args)) return 0;
  if (world != "arm7") flags.Fail("--world is '" + world + "', but must be arm7");
  flags.Check([&] {
    o.command_level = models::ParseCommandLevel(command);
    o.Validate();
  });
  flags.CheckOutput("out", out);
  if (!IsStandardOutput(out)) {
    flags.CheckFlag("out", [&] { DatasetFormatFromPath(out); });  // refuse a bad extension before any work
  }

  const auto start = std::chrono::steady_clock::now();
  const Dataset dataset = models::GenerateArm7(o, seed);
  WriteDataset(dataset, out);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out),
                 "wrote %lld transitions (%zu episodes, %d operators, %d tasks, seed %llu) to %s in %.2f s\n",
                 static_cast<long long>(dataset.num_transitions()), dataset.episodes.size(), o.num_operators,
                 o.num_tasks, static_cast<unsigned long long>(seed), out.c_str(), seconds);
  }
  return 0;
}

}  // namespace hpn::cli
