// hpn/worlds/world.h: what a world is to hpn (docs/method.md §6).
//
// A world is a simulator of teleoperated demonstrations, or a description of imported
// ones: its named state, action and command variables with units and bounds; which
// state variables the operator's action drives and which move only through contact or
// on their own; a corpus generated from a seed; its options as JSON; and, where it has
// them, a camera scene (o = r(z, c)) and a closed loop (a controller in place of the
// operators, and whether the episode succeeded).
//
// Worlds are made by name through the registry (hpn/worlds/world_registry.h), which the
// CLI, Python and the studies share:
//
//   std::unique_ptr<hpn::worlds::World> w = hpn::worlds::MakeWorld("stack", {{"num_operators", 3}});
//   hpn::Dataset d = w->Generate(/*seed=*/0);
//   if (auto loop = w->ClosedLoopOf(0)) { ... loop->RunEpisode(id, task, controller) ... }
#ifndef HPN_WORLDS_WORLD_H_
#define HPN_WORLDS_WORLD_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/dataset.h"
#include "hpn/internal/enum_names.h"
#include "hpn/models/pixels/observation_model.h"

namespace hpn::worlds {

// How the operator's action reaches a state variable: the candidate pasts of reverse
// scoring move driven variables through the action and contact ones only through what
// the action drives (docs/method.md §2.2).
//   driven   the action moves it directly (an arm's joints, its gripper)
//   contact  it moves only when something the action drives touches it (a cube)
//   passive  it moves on its own or not at all, never through the action
enum class Actuation { kDriven, kContact, kPassive };
HPN_ENUM_NAMES(Actuation, ParseActuation, "actuation", {Actuation::kDriven, "driven"},
               {Actuation::kContact, "contact"}, {Actuation::kPassive, "passive"})

struct Variable {
  std::string name;
  std::string unit;
  double lower = -std::numeric_limits<double>::infinity();  // where the world keeps it (joint limits)
  double upper = std::numeric_limits<double>::infinity();
  Actuation actuation = Actuation::kDriven;                 // of a state variable
};

struct Variables {
  std::vector<Variable> state, action, command;

  // The indices of the state variables moved as `actuation` says, in order.
  std::vector<int> StateIndices(Actuation actuation) const;
  nlohmann::json ToJson() const;
};

// How a generated corpus is laid out: every (repetition, operator, task) episode.
struct WorldSizes {
  int num_operators = 0;
  int num_tasks = 0;
  int episodes_per_operator_task = 0;
  int steps_per_episode = 0;

  int num_episodes() const { return num_operators * num_tasks * episodes_per_operator_task; }
  // {"num_operators", "num_tasks", "episodes_per_operator_task", "steps_per_episode"}: the
  // options every generating world has, by these names.
  nlohmann::json ToJson() const;
};

// The action for state z and command u.
using Controller = std::function<Eigen::VectorXd(const Eigen::VectorXd& z, const Eigen::VectorXd& u)>;

// A world drawn from one seed (its operators and tasks), run with a controller in the
// operators' place. The world's own commander gives u from the state.
class ClosedLoop {
 public:
  virtual ~ClosedLoop() = default;

  virtual int num_operators() const = 0;
  virtual int num_tasks() const = 0;
  // One episode of `task_id` (placements and noise from the stream of `episode_id`), with
  // its states, actions, commands, phases and success recorded as a corpus episode's.
  virtual Episode RunEpisode(int64_t episode_id, int task_id, const Controller& controller) const = 0;
  // `count` further episodes of the world's own operators, ids first_id, first_id + 1, ...
  // (operator i % K, task (i / K) % T): demonstrations beyond the corpus.
  virtual Dataset Demonstrations(int count, int64_t first_id) const = 0;
  // Operator `operator_id` as a controller, the privileged ceiling (it reads the state,
  // not u; it keeps memory: one per episode), noise from `seed`.
  virtual Controller Scripted(int operator_id, uint64_t seed) const = 0;
  // Uniform random actions within their bounds: the floor.
  virtual Controller Random(uint64_t seed) const = 0;
  // The name of an episode's phase value (the last phase says how far a failure got).
  virtual std::string PhaseName(int phase) const = 0;
};

class World {
 public:
  virtual ~World() = default;

  // The registry's name of the world ("arm7").
  virtual const std::string& name() const = 0;
  virtual Variables variables() const = 0;
  virtual WorldSizes sizes() const = 0;
  // How many leading state variables pose the robot (its joint positions): what its camera
  // scene moves with the action, and what the pixel models read from frames. Default:
  // every state variable.
  virtual int pose_dims() const;
  // Every option of its registry table with its value: MakeWorld(name(), options()) makes
  // this world again when it was made from options (a world rebuilt from a dataset, or
  // set up in C++ beyond its table, may hold more than its options say).
  virtual nlohmann::json options() const = 0;
  // What a study's report says of the world beside its name and sizes (arm7: its
  // difficulty; stack: its command level and torque noise).
  virtual nlohmann::json ReportJson() const = 0;

  // The corpus of `seed`, bit for bit the same for the same seed. Throws
  // std::invalid_argument for a world of imported data, which has none.
  virtual Dataset Generate(uint64_t seed) const = 0;
  // The world's camera scene, or nullptr when it has none.
  virtual std::unique_ptr<models::ObservationModel> Scene(const models::RenderOptions& options) const;
  // The world drawn from `seed` in closed loop, or nullptr when it has no closed loop.
  virtual std::unique_ptr<ClosedLoop> ClosedLoopOf(uint64_t seed) const;
};

// The variables a dataset's metadata names (units as recorded), unbounded and driven:
// what is known of a world of imported data.
Variables VariablesOf(const DatasetMetadata& metadata);

}  // namespace hpn::worlds

#endif  // HPN_WORLDS_WORLD_H_
