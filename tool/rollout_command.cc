// hpn rollout --world stack --interface G --episodes 40 --seeds 0,1,2,3 (or --seed S) --out report.json
// Closed-loop episodes of a world that has a closed loop (stack): the world's commander
// gives u from the state, the controller (the adapted interface g of hpn adapt
// --save-interface, or the scripted operators, or random actions) the action; success
// per episode and its rate per seed.
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "hpn/models/model_io.h"
#include "hpn/report.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/stack_studies.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::cli {

int RunRollout(const Args& args) {
  std::string world_name = "stack", interface_path, controller = "interface", out;
  int episodes = 40;
  SeedsFlags seed_flags("0");
  Flags flags("rollout", "--world stack --interface G --episodes N --seeds S,... --out R");
  flags.Add("world", &world_name, "world to run in closed loop (one that has one: stack)")
      .Add("controller", &controller, "interface (g of --interface), scripted (the world's operators: the ceiling) "
                                      "or random; without --interface the world is the default stack world of seed 0")
      .Optional("interface", &interface_path, "adapted interface g (hpn adapt --save-interface); its file names the world")
      .Add("episodes", &episodes, "closed-loop episodes per seed")
      .Required("out", &out, "report to write (JSON; - for standard output)")
      .Switch("quiet,q", "print nothing on success");
  seed_flags.Add(flags, " (each draws its own evaluation episodes: placements, noise)");
  if (!flags.Parse(args)) return 0;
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

  // The world: the interface's own (where it was adapted), else --world's default of seed 0.
  std::unique_ptr<worlds::World> world = flags.CheckFlag("world", [&] { return worlds::MakeWorld(world_name); });
  uint64_t world_seed = 0;
  models::RegressionNetwork g;
  nlohmann::json config = {{"controller", controller}, {"episodes", episodes}};
  if (flags.Given("interface")) {
    g = flags.Load("interface", [&] { return models::LoadInterfaceModel(interface_path); });
    const nlohmann::json training = models::LoadModelTraining(interface_path);
    if (!training.contains("world_config") || !training["world_config"].is_object()) {
      flags.Fail("--interface " + interface_path + " does not record the world it was adapted in (world_config)");
    }
    DatasetMetadata adapted_in;
    adapted_in.world = training.value("world", "");
    adapted_in.world_config_json = training["world_config"].dump();
    world = flags.CheckFlag("interface", [&] { return worlds::WorldOfDataset(adapted_in); });
    if (flags.Given("world") && !flags.Defaulted("world") && world->name() != world_name) {
      flags.Fail("--interface " + interface_path + " was adapted in world " + world->name() + ", not " + world_name);
    }
    world_seed = training["world_config"].value("seed", uint64_t{0});
    const worlds::Variables v = world->variables();
    const size_t inputs = v.state.size() + v.command.size();
    if (static_cast<size_t>(g.input_dim()) != inputs || static_cast<size_t>(g.output_dim()) != v.action.size()) {
      flags.Fail("--interface " + interface_path + " maps " + std::to_string(g.input_dim()) + " inputs to " +
                 std::to_string(g.output_dim()) + " actions, but the " + world->name() + " world needs " +
                 std::to_string(inputs) + " to " + std::to_string(v.action.size()));
    }
    config["interface"] = interface_path;
    config["interface_training"] = training;
    config["interface_training"].erase("world_config");
  }
  const std::unique_ptr<worlds::ClosedLoop> loop = world->ClosedLoopOf(world_seed);
  if (!loop) {
    flags.Fail("world " + world->name() + (flags.Given("interface") ? " (where --interface was adapted)" : "") +
               " has no closed loop to run");
  }
  config["world_seed"] = world_seed;
  const int k = loop->num_operators();
  studies::SeededRuns<studies::ClosedLoopEvaluation> runs = studies::RepeatOverSeeds<studies::ClosedLoopEvaluation>(
      seeds, studies::SeedScope::kDraws, nullptr, [&](uint64_t seed) {
        // Evaluation episodes of their own, past the corpus's and the studies' ids.
        const int64_t first_id = 3'000'000 + static_cast<int64_t>(seed) * 100'000;
        return studies::EvaluateClosedLoop(
            *loop,
            [&](int64_t id) -> worlds::Controller {
              if (controller == "scripted") return loop->Scripted(static_cast<int>(id % k), DeriveSeed(seed, id));
              if (controller == "random") return loop->Random(DeriveSeed(seed, id));
              return studies::InterfaceController(g);
            },
            episodes, first_id);
      });
  nlohmann::json& report = runs.report;
  report.erase("records");
  if (report["std"].is_object()) report["std"].erase("records");
  studies::StampReport(report, "rollout", "rollout", config);
  WriteJsonReport(report, out);
  if (!flags.Given("quiet")) {
    const MeanAndStd success = runs.Summary(&studies::ClosedLoopEvaluation::success_rate);
    std::fprintf(Flags::SummaryStream(out), "%s controller, %d episodes x %zu seeds: success rate %.3f (std %s); wrote %s\n",
                 controller.c_str(), episodes, seeds.size(), success.mean,
                 std::isnan(success.std) ? "-" : hpn::internal::FormatValue(success.std).c_str(), out.c_str());
  }
  return 0;
}

}  // namespace hpn::cli
