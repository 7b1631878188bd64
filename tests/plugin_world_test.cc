// A fourth world plugs in through the World seam alone: a 2-link planar arm, defined in
// this file and registered with one call, runs hpn generate, train, score and a study
// (hpn demo) with no edit anywhere else in hpn. The tool runs in this process
// (cli::ToolMain), so it sees the registration.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hpn/dataset_io.h"
#include "hpn/models/habits/operator_style.h"
#include "hpn/rng.h"
#include "hpn/studies/study_world.h"
#include "hpn/worlds/world_registry.h"
#include "cli_util.h"
#include "test_util.h"
#include "tool_main.h"

namespace hpn {
namespace {

constexpr double kDt = 0.05;
constexpr double kLimit = 2.5;     // rad, both joints
constexpr double kMaxSpeed = 1.5;  // rad/s

struct PlanarOptions {
  int num_operators = 3, num_tasks = 2, episodes_per_operator_task = 4, steps_per_episode = 40;
  double process_noise = 1e-3;  // rad
};

Eigen::Vector2d Reach(const Eigen::Vector2d& q) {  // the hand of two unit links
  return {std::cos(q[0]) + std::cos(q[0] + q[1]), std::sin(q[0]) + std::sin(q[0] + q[1])};
}

// The world: z = (q1, q2), a = joint velocities, u = the hand's target (x, y). Operators
// track the target through the Jacobian's transpose with a gain and a joint-velocity bias
// of their own, then their style (the shared OperatorStyle) adds noise.
class Planar2 final : public worlds::World {
 public:
  explicit Planar2(PlanarOptions o) : o_(o) {}

  const std::string& name() const override { return name_; }
  worlds::Variables variables() const override {
    worlds::Variables v;
    for (const char* q : {"q1", "q2"}) v.state.push_back({q, "rad", -kLimit, kLimit, worlds::Actuation::kDriven});
    for (const char* w : {"w1", "w2"}) v.action.push_back({w, "rad/s", -kMaxSpeed, kMaxSpeed});
    for (const char* x : {"target_x", "target_y"}) v.command.push_back({x, "m"});
    return v;
  }
  worlds::WorldSizes sizes() const override {
    return {o_.num_operators, o_.num_tasks, o_.episodes_per_operator_task, o_.steps_per_episode};
  }
  nlohmann::json options() const override {
    nlohmann::json j = sizes().ToJson();
    j["process_noise"] = o_.process_noise;
    return j;
  }
  nlohmann::json ReportJson() const override { return {{"process_noise", o_.process_noise}}; }

  Dataset Generate(uint64_t seed) const override {
    std::mt19937_64 world_rng(DeriveSeed(seed, 0));
    const std::vector<double> gains = Stratified(o_.num_operators, 1.0, 4.0, world_rng);
    const std::vector<double> biases = Stratified(o_.num_operators, -0.4, 0.4, world_rng);
    const models::OperatorStyle style{.smoothing = 0.0, .pause_probability = 0.0, .tremor_amplitude = 0.0,
                                      .action_noise = 0.02};
    std::vector<Eigen::Vector2d> targets;
    for (int t = 0; t < o_.num_tasks; ++t) targets.push_back(Reach({Uniform(world_rng, -1, 1), Uniform(world_rng, 0.3, 2)}));

    Dataset d;
    d.metadata.world = name_;
    d.metadata.seed = seed;
    d.metadata.dt = kDt;
    d.metadata.command_level = "oracle";
    const worlds::Variables v = variables();
    for (const auto& [list, dims] : {std::pair{&v.state, &d.metadata.state}, {&v.action, &d.metadata.action},
                                     {&v.command, &d.metadata.command}}) {
      for (const worlds::Variable& x : *list) dims->names.push_back(x.name), dims->units.push_back(x.unit);
    }
    for (int k = 0; k < o_.num_operators; ++k) d.metadata.operator_names.push_back("op" + std::to_string(k));
    for (int t = 0; t < o_.num_tasks; ++t) d.metadata.task_names.push_back("target" + std::to_string(t));
    d.metadata.world_config_json = nlohmann::json{{"world", name_}, {"seed", seed}, {"options", options()}}.dump();
    int64_t id = 0;
    for (int r = 0; r < o_.episodes_per_operator_task; ++r) {
      for (int k = 0; k < o_.num_operators; ++k) {
        for (int t = 0; t < o_.num_tasks; ++t, ++id) d.episodes.push_back(RollOut(id, k, t, gains[k], biases[k], style, targets[t], seed));
      }
    }
    return d;
  }

 private:
  Episode RollOut(int64_t id, int k, int task, double gain, double bias, const models::OperatorStyle& style,
                  const Eigen::Vector2d& target, uint64_t seed) const {
    std::mt19937_64 rng(DeriveSeed(seed, 1 + id));
    models::ActionPipeline pipeline(style, 2);
    const int T = o_.steps_per_episode;
    Episode e{.episode_id = id, .operator_id = k, .task_id = task};
    e.states.resize(2, T), e.actions.resize(2, T), e.next_states.resize(2, T), e.commands.resize(2, T);
    Eigen::Vector2d q(Uniform(rng, -0.5, 0.5), Uniform(rng, 0.5, 1.5));
    for (int t = 0; t < T; ++t) {
      Eigen::Matrix2d j;
      j << -std::sin(q[0]) - std::sin(q[0] + q[1]), -std::sin(q[0] + q[1]), std::cos(q[0]) + std::cos(q[0] + q[1]),
          std::cos(q[0] + q[1]);
      const Eigen::Vector2d a0 = gain * j.transpose() * (target - Reach(q)) + Eigen::Vector2d::Constant(bias);
      Eigen::Vector2d a = pipeline.Apply(a0, t * kDt, rng);
      a = a.cwiseMax(-kMaxSpeed).cwiseMin(kMaxSpeed);
      Eigen::Vector2d next = q + kDt * a;
      for (int i = 0; i < 2; ++i) next[i] = std::clamp(next[i] + o_.process_noise * StandardNormal(rng), -kLimit, kLimit);
      e.states.col(t) = q, e.actions.col(t) = a, e.next_states.col(t) = next, e.commands.col(t) = target;
      e.steps.push_back(t), e.phases.push_back(0);
      q = next;
    }
    return e;
  }

  const std::string name_ = "planar2";
  PlanarOptions o_;
};

// The one registration call a new world needs.
void RegisterPlanar2() {
  static const bool registered = [] {
    using K = worlds::OptionKind;
    worlds::RegisterWorld(
        {.name = "planar2",
         .summary = "a 2-link planar arm (the plug-in test's)",
         .options = [] {
           std::vector<worlds::WorldOption> options = worlds::SizeOptions();
           options.push_back({"process_noise", "process-noise", "std of the noise on z' (rad)", K::kDouble});
           return options;
         }(),
         .quick_options = {{"num_operators", 3}, {"episodes_per_operator_task", 4}},
         .make = [](const nlohmann::json& j) {
           PlanarOptions o;
           o.num_operators = j.value("num_operators", o.num_operators);
           o.num_tasks = j.value("num_tasks", o.num_tasks);
           o.episodes_per_operator_task = j.value("episodes_per_operator_task", o.episodes_per_operator_task);
           o.steps_per_episode = j.value("steps_per_episode", o.steps_per_episode);
           o.process_noise = j.value("process_noise", o.process_noise);
           return std::make_unique<Planar2>(o);
         }});
    return true;
  }();
  (void)registered;
}

// The tool's exit code for a command line, run in this process; its error line, if any,
// goes to the test's log.
int RunTool(const std::string& line) {
  std::vector<std::string> words = {"hpn"};
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  cli::ToolIdentity identity;
  identity.report_error = [](const std::string& error) { std::fputs(error.c_str(), stderr); };
  return cli::ToolMain(static_cast<int>(argv.size()), argv.data(), identity);
}

TEST(PluginWorld, RunsGenerateTrainScoreAndAStudyThroughTheTool) {
  RegisterPlanar2();
  testing::TempDir dir;
  const std::string data = (dir / "d.h5").string(), f = (dir / "f.json").string(), g = (dir / "g.json").string(),
                    report = (dir / "r.json").string();
  ASSERT_EQ(RunTool("generate --world planar2 --operators 3 --tasks 2 --episodes 6 --seed 1 -q --out " + data), 0);
  const Dataset d = ReadDataset(data);
  EXPECT_EQ(d.metadata.world, "planar2");
  EXPECT_EQ(d.episodes.size(), 3u * 2 * 6);
  EXPECT_EQ(d.metadata.state.names, (std::vector<std::string>{"q1", "q2"}));
  // Another world's option is refused for this one, with a one-line usage error.
  EXPECT_EQ(RunTool("generate --world planar2 --waypoints 3 -q --out " + (dir / "x.h5").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.h5"));

  ASSERT_EQ(RunTool("train dynamics --data " + data + " --hidden 32,32 --epochs 200 --seed 0 -q --out " + f), 0);
  ASSERT_EQ(RunTool("train habit --data " + data + " --hidden 32,32 --epochs 300 --seed 0 -q --out " + g), 0);
  ASSERT_EQ(RunTool("score --data " + data + " --dynamics " + f + " --habits " + g +
                    " --candidates 8 --trials 60 --seeds 0 -q --out " + report),
            0);
  const nlohmann::json r = testing::ReadJsonFile(report);
  // The operators' gains and smoothing differ: their own habit prior beats another's.
  EXPECT_GT(r["win_rate"].get<double>(), 0.5) << r.dump();
  EXPECT_GT(r["physics_calibration"].get<double>(), 0.5) << r.dump();

  // A study: the main job on the plug-in world, at its quick size.
  const std::filesystem::path demo = dir / "demo";
  ASSERT_EQ(RunTool("demo --world planar2 --quick --epochs 10 --trials 30 --candidates 8 -q --out-dir " + demo.string()),
            0);
  const nlohmann::json study = testing::ReadJsonFile(demo / "report.json");
  EXPECT_EQ(study["world"]["world"], "planar2");  // the dataset's world_config
  const nlohmann::json& config = study["config"]["world"];
  EXPECT_EQ(config["world"], "planar2");
  EXPECT_EQ(config["operators"], 3);
  EXPECT_EQ(config["process_noise"], 1e-3);  // the world's own report field
  EXPECT_GT(study["win_rate"].get<double>(), 0.5) << study.dump();
  EXPECT_TRUE(std::filesystem::exists(demo / "planar2.h5"));
}

TEST(PluginWorld, TheStudyRecipeMakesItsWorldFromTheRegistry) {
  RegisterPlanar2();
  const studies::StudyWorld w = studies::MakeStudyWorld(studies::StudyWorldOptions::Quick("planar2"), 3, {.f = false});
  EXPECT_EQ(w.world->name(), "planar2");
  EXPECT_EQ(w.data.episodes.size(), 3u * 2 * 4);
  EXPECT_EQ(w.config["world"], "planar2");
  // Same seed, same world, bit for bit; another seed, another world.
  EXPECT_EQ(w.data.episodes[0].states, w.world->Generate(3).episodes[0].states);
  EXPECT_NE(w.data.episodes[0].states, w.world->Generate(4).episodes[0].states);
}

TEST(WorldRegistry, RefusesWhatItCannotMake) {
  EXPECT_THROW(worlds::MakeWorld("moon"), std::invalid_argument);
  EXPECT_THROW(worlds::MakeWorld("stack", {{"waypoints_per_task", 3}}), std::invalid_argument);  // arm7's
  EXPECT_THROW(worlds::MakeWorld("arm7", {{"num_operators", 2.5}}), std::invalid_argument);
  EXPECT_THROW(worlds::MakeWorld("arm7", {{"num_operators", 0}}), std::domain_error);
  EXPECT_THROW(worlds::MakeWorld("arm7", {{"preset", "lunar"}}), std::invalid_argument);
  // A flag two worlds share must mean the same kind of value.
  EXPECT_THROW(worlds::RegisterWorld({.name = "bad", .options = {{"n", "operators", "", worlds::OptionKind::kDouble}},
                                      .make = [](const nlohmann::json&) { return worlds::MakeWorld("arm7"); }}),
               std::invalid_argument);
  EXPECT_THROW(worlds::RegisterWorld({.name = "arm7", .make = [](const nlohmann::json&) { return worlds::MakeWorld("arm7"); }}),
               std::invalid_argument);
}

// Every option away from its default: options() names them all, and the world they make
// again generates the same corpus.
TEST(WorldRegistry, OptionsMakeTheSameWorldAgain) {
  const std::vector<std::pair<std::string, nlohmann::json>> worlds = {
      {"arm7",
       {{"num_operators", 3}, {"num_tasks", 2}, {"episodes_per_operator_task", 1}, {"steps_per_episode", 20},
        {"waypoints_per_task", 3}, {"command_level", "mid"}, {"mid_command_grid", 0.2}, {"mid_command_noise", 0.02},
        {"start_noise", 0.03}, {"preset", "droid-like"}, {"habit_preset", "distinct"}, {"habit_spread", 0.5},
        {"action_noise_scale", 1.5}, {"process_noise", 2e-3}, {"state_noise", 1e-3}}},
      {"stack",
       {{"num_operators", 2}, {"num_tasks", 1}, {"episodes_per_operator_task", 1}, {"steps_per_episode", 15},
        {"command_level", "mid"}, {"mid_command_grid", 0.03}, {"mid_command_noise", 0.002},
        {"placement_jitter", 0.02}, {"start_noise", 0.04}, {"torque_noise", 0.02}}}};
  for (const auto& [name, options] : worlds) {
    const auto w = worlds::MakeWorld(name, options);
    const nlohmann::json written = w->options();
    for (const auto& [key, value] : options.items()) {
      if (key != "preset" && key != "habit_preset") {
        EXPECT_EQ(written[key], value) << name << " " << key;
      }
    }
    const auto again = worlds::MakeWorld(name, written);
    EXPECT_EQ(again->options(), written) << name;
    EXPECT_EQ(again->ReportJson(), w->ReportJson()) << name;
    const Dataset a = w->Generate(1), b = again->Generate(1);
    ASSERT_EQ(a.episodes.size(), b.episodes.size()) << name;
    for (size_t e = 0; e < a.episodes.size(); ++e) {
      EXPECT_EQ(a.episodes[e].states, b.episodes[e].states) << name << " episode " << e;
      EXPECT_EQ(a.episodes[e].commands, b.episodes[e].commands) << name << " episode " << e;
    }
    EXPECT_EQ(a.metadata.world_config_json, b.metadata.world_config_json) << name;
  }
  // The knobs over the preset: droid-like's noise with a habit spread of its own.
  const auto knob = worlds::MakeWorld("arm7", {{"preset", "droid-like"}, {"habit_spread", 0.5}});
  EXPECT_EQ(knob->ReportJson()["difficulty"]["habit_spread"], 0.5);
  EXPECT_EQ(knob->ReportJson()["difficulty"]["process_noise"], 1e-2);
}

TEST(WorldRegistry, ADatasetNamesItsWorld) {
  const Dataset stack = worlds::MakeWorld("stack", {{"num_operators", 2}, {"num_tasks", 1},
                                                   {"episodes_per_operator_task", 1}, {"steps_per_episode", 12}})
                            ->Generate(5);
  const auto world = worlds::WorldOfDataset(stack.metadata);
  EXPECT_EQ(world->name(), "stack");
  EXPECT_EQ(world->sizes().num_operators, 2);
  // The cubes move only through contact; the arm's joints are driven and bounded.
  const worlds::Variables v = world->variables();
  EXPECT_EQ(v.state.size(), static_cast<size_t>(stack.metadata.state.size()));
  EXPECT_EQ(v.StateIndices(worlds::Actuation::kContact).size(), 14u);
  EXPECT_EQ(v.StateIndices(worlds::Actuation::kDriven).size(), 15u);
  EXPECT_TRUE(std::isfinite(v.state[0].lower) && std::isfinite(v.state[0].upper));
  // Its closed loop is the dataset's drawn world: the same episode as the corpus's for the
  // corpus's own episode id.
  const auto loop = world->ClosedLoopOf(5);
  ASSERT_NE(loop, nullptr);
  EXPECT_EQ(loop->Demonstrations(1, 0).episodes[0].actions, stack.episodes[0].actions);
  EXPECT_EQ(worlds::MakeWorld("arm7")->ClosedLoopOf(0), nullptr);
  // An imported dataset's world has metadata only.
  DatasetMetadata imported = stack.metadata;
  imported.world = "robomimic";
  const auto robomimic = worlds::WorldOfDataset(imported);
  EXPECT_EQ(robomimic->variables().state.size(), v.state.size());
  EXPECT_THROW(robomimic->Generate(0), std::invalid_argument);
  EXPECT_EQ(robomimic->Scene({}), nullptr);
  EXPECT_THROW(worlds::SceneOfDataset(imported, {}), std::invalid_argument);
}

}  // namespace
}  // namespace hpn
