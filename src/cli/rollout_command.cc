// hpn rollout --world stack --interface G --episodes 40 --seeds 0,1,2,3 (or --seed S) --out report.json
// Closed-loop episodes of the stack world: the world's commander gives u from the state,
// the controller (the adapted interface g of hpn adapt --save-interface, or the scripted
// operators, or random actions) the action; success per episode and its rate per seed.
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/models/model_io.h"
#include "hpn/models/stack_world.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/stack_studies.h"

namespace hpn::cli {

int RunRollout(const Args& args) {
  std::string world_name = "stack", interface_path, controller = "interface", out;
  int episodes = 40;
  SeedsFlags seed_flags("0");
  Flags flags("rollout", "--world stack --interface G --episodes N --seeds S,... --out R");
  flags.Add("world", &world_name, "world to run in closed loop (stack)")
      .Add("controller", &controller, "interface (g of --interface), scripted (the world's operators: the ceiling) "
                                      "or random; without --interface the world is the default stack world of seed 0")
      .Optional("interface", &interface_path, "adapted interface g (hpn adapt --save-interface); its file names the world")
      .Add("episodes", &episodes, "closed-loop episodes per seed")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "print nothing on success");
  seed_flags.Add(flags, " (each draws its own evaluation episodes: placements, noise)");
  if (!flags.Parse(args)) return 0;
  if (world_name != "stack") flags.Fail("--world is '" + world_name + "', but only stack has a closed loop");
  if (controller != "interface" && controller != "scripted" && controller != "random") {
    flags.Fail("--controller is '" + controller + "', but must be interface, scripted or random");
  }
  if (controller == "interface" && !flags.Given("interface")) flags.Fail("--controller interface needs --interface G");
  // Each seed's episodes take ids of their own, 100,000 apart.
  if (episodes < 1 || episodes > 100000) {
    flags.Fail("--episodes is " + std::to_string(episodes) + ", but must be between 1 and 100000");
  }
  const std::vector<uint64_t> seeds = seed_flags.Seeds(flags);
  for (const uint64_t s : seeds) {
    if (s > 1'000'000) flags.Fail("--seeds has " + std::to_string(s) + ", but rollout seeds must be at most 1000000");
  }
  flags.CheckOutput("out", out);

  // The world: the interface's own (where it was adapted), else the default stack world.
  models::StackWorld world = models::MakeStackWorld({}, 0);
  models::RegressionNetwork g;
  nlohmann::json config = {{"controller", controller}, {"episodes", episodes}};
  if (flags.Given("interface")) {
    g = flags.Load("interface", [&] { return models::LoadInterfaceModel(interface_path); });
    const nlohmann::json training = models::LoadModelTraining(interface_path);
    if (training.value("world", "") != "stack" || !training.contains("world_config")) {
      flags.Fail("--interface " + interface_path + " was not adapted on a stack dataset (its training names world '" +
                 training.value("world", "?") + "')");
    }
    world = flags.CheckFlag("interface", [&] { return models::StackWorldFromJson(training["world_config"]); });
    if (g.input_dim() != models::StackPhysics::kStateDim + 4 || g.output_dim() != models::StackPhysics::kActionDim) {
      flags.Fail("--interface " + interface_path + " maps " + std::to_string(g.input_dim()) + " inputs to " +
                 std::to_string(g.output_dim()) + " actions, but the stack world needs 33 to 8");
    }
    config["interface"] = interface_path;
    config["interface_training"] = training;
    config["interface_training"].erase("world_config");
  }
  config["world_seed"] = world.seed;
  const int k = world.options.num_operators;
  nlohmann::json report = studies::RepeatOverSeeds(seeds, studies::SeedScope::kDraws, [&](uint64_t seed) {
    // Evaluation episodes of their own, past the corpus's and the studies' ids.
    const int64_t first_id = 3'000'000 + static_cast<int64_t>(seed) * 100'000;
    return studies::EvaluateClosedLoop(
        world,
        [&](int64_t id) -> models::StackController {
          if (controller == "scripted") return models::ScriptedStackController(world, static_cast<int>(id % k), DeriveSeed(seed, id));
          if (controller == "random") return models::RandomStackController(world, DeriveSeed(seed, id));
          return studies::InterfaceController(g);
        },
        episodes, first_id);
  });
  report.erase("records");
  if (report["std"].is_object()) report["std"].erase("records");
  studies::StampReport(report, "rollout", "rollout", config);
  WriteJsonReport(report, out);
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out), "%s controller, %d episodes x %zu seeds: success rate %.3f (std %s); wrote %s\n",
                 controller.c_str(), episodes, seeds.size(), report["success_rate"].get<double>(),
                 report["std"]["success_rate"].is_null() ? "-" : hpn::internal::FormatValue(report["std"]["success_rate"].get<double>()).c_str(),
                 out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
