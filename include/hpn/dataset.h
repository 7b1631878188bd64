// hpn/dataset.h: the data model of docs/method.md §1 -- transitions, episodes, datasets.
//
// A transition is (state z, action a, next state z', command u, operator, task,
// episode, step). Transitions are stored per episode, one transition per column:
//
//   episode.states       state_dim   x T     z_t
//   episode.actions      action_dim  x T     a_t
//   episode.next_states  state_dim   x T     z_{t+1}
//   episode.commands     command_dim x T     u_t
//
// The operator and task are constant within an episode. Every dimension has a name and
// a unit (DatasetMetadata), and the metadata records the world and the seed that made
// the data, so a file says how to make it again.
//
//   hpn::Dataset d = hpn::ReadDataset("arm7.h5");
//   for (const hpn::Episode& e : d.episodes)
//     std::cout << e.operator_id << " " << e.num_transitions() << "\n";
#ifndef HPN_DATASET_H_
#define HPN_DATASET_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hpn {

// Version of the on-disk layout written by this build (HDF5 and CSV alike). Readers
// accept files of this version or older; newer files are refused. Version 2 added the
// episodes' `success` (an HDF5 attribute, a CSV column); version 1 files read without it.
// Version 3 added rendered observations (HDF5 only; hpn/observations.h).
inline constexpr int kDatasetFormatVersion = 3;

// Names and units of the components of one vector quantity (e.g. the state).
struct NamedDimensions {
  std::vector<std::string> names;
  std::vector<std::string> units;

  int size() const { return static_cast<int>(names.size()); }
};

// What a file's rendered observations are (hpn/observations.h); empty cameras: none.
struct ObservationMetadata {
  std::vector<std::string> cameras;         // e.g. cam0, cam1
  int image_height = 0;                     // px
  int image_width = 0;                      // px
  std::vector<std::string> nuisance_names;  // the P components of c, per frame
  std::string render_config_json;           // how the frames were made (renderer, ranges, seed)

  bool empty() const { return cameras.empty(); }
};

struct DatasetMetadata {
  int format_version = kDatasetFormatVersion;
  std::string world;               // e.g. "arm7"
  uint64_t seed = 0;               // the seed the world generator was given
  double dt = 0.0;                 // seconds between z and z'
  std::string command_level;       // "oracle", "mid" or "coarse" (docs/method.md §4)
  NamedDimensions state;
  NamedDimensions action;
  NamedDimensions command;
  std::vector<std::string> operator_names;  // index = operator id, size K
  std::vector<std::string> task_names;      // index = task id
  std::string world_config_json;   // the generator's full configuration, as JSON text
  ObservationMetadata observations;  // rendered frames in the file, if any
  // Named subsets of the episodes (robomimic's filter keys, e.g. "train", "valid"): the
  // episode ids of each. Written as the file's mask/ group; empty for most datasets.
  std::map<std::string, std::vector<int64_t>> masks;

  int num_operators() const { return static_cast<int>(operator_names.size()); }
  int num_tasks() const { return static_cast<int>(task_names.size()); }
};

struct Episode {
  int64_t episode_id = 0;
  int operator_id = 0;
  int task_id = 0;
  Eigen::MatrixXd states;        // state_dim x T
  Eigen::MatrixXd actions;       // action_dim x T
  Eigen::MatrixXd next_states;   // state_dim x T
  Eigen::MatrixXd commands;      // command_dim x T
  std::vector<int64_t> steps;    // T: step index within the episode
  std::vector<int> phases;       // T: task phase (waypoint index) at that step
  std::optional<bool> success;   // whether the episode achieved its task, where the world says

  int64_t num_transitions() const { return states.cols(); }
};

// One transition, copied out of an episode.
struct Transition {
  Eigen::VectorXd state;
  Eigen::VectorXd action;
  Eigen::VectorXd next_state;
  Eigen::VectorXd command;
  int operator_id = 0;
  int task_id = 0;
  int64_t episode_id = 0;
  int64_t step = 0;
  int phase = 0;
};

// All transitions of a dataset side by side, one per column, for training and scoring.
struct TransitionTable {
  Eigen::MatrixXd states;
  Eigen::MatrixXd actions;
  Eigen::MatrixXd next_states;
  Eigen::MatrixXd commands;
  std::vector<int> operator_ids;
  std::vector<int> task_ids;
  std::vector<int64_t> episode_ids;
  std::vector<int64_t> steps;
  std::vector<int> phases;

  int64_t size() const { return states.cols(); }
  // The bytes its arrays hold in memory.
  int64_t Bytes() const;
  // The transitions at `columns`, in that order. Throws std::invalid_argument for an
  // index out of range.
  TransitionTable Select(const std::vector<int64_t>& columns) const;
};

// A TransitionTable gathered episode by episode, as Dataset::Flatten lays it out. With
// `expected` transitions reserved upfront, appending them allocates nothing more (more
// than expected grow the table geometrically; fewer shrink it once in Finish).
class TransitionTableBuilder {
 public:
  TransitionTableBuilder(const DatasetMetadata& metadata, int64_t expected);
  void Append(const Episode& episode);
  TransitionTable Finish();

 private:
  void Reserve(int dz, int da, int du, int64_t columns);

  TransitionTable table_;
  int64_t size_ = 0;
};

struct Dataset {
  DatasetMetadata metadata;
  std::vector<Episode> episodes;

  int64_t num_transitions() const;
  Transition transition(int episode_index, int64_t t) const;
  TransitionTable Flatten() const;
};

// The physical range of every state, action and command value, in its dimension's unit
// (rad, m, rad/s, ...): |x| <= 1e6. No robot state is a million of its units away from
// zero; such a value is a unit error (mm for m), a sentinel or corruption, and would
// overflow the squared distances and Gram matrices scoring builds from it.
inline constexpr double kMaxPhysicalMagnitude = 1e6;

// Checks shapes, finiteness, the physical range and ids against the metadata. Throws
// DatasetError naming `source` (a file name, or "<memory>"), the field, the episode and
// the row of the first problem found. Readers call it on every file they load; writers
// before they write.
void ValidateDataset(const Dataset& dataset, const std::string& source);

// Its parts, for readers that see one episode at a time (EpisodeStream): the metadata
// alone, then each episode against it.
void ValidateMetadata(const DatasetMetadata& metadata, const std::string& source);
// Throws DatasetError (kCorrupted) naming the first episode id two episodes share; `why`
// ends the message ("so a mask naming it is ambiguous"). The writers call it: a file
// whose episodes share an id does not read back (a reader tells episodes apart by id).
void CheckUniqueEpisodeIds(const Dataset& dataset, const std::string& source, const std::string& why);
class EpisodeValidator {
 public:
  EpisodeValidator(const DatasetMetadata& metadata, std::string source);
  void Check(const Episode& episode) const;

 private:
  DatasetMetadata metadata_;
  std::string source_;
  std::vector<std::optional<int>> waypoints_;  // per task, from world_config
};

}  // namespace hpn

#endif  // HPN_DATASET_H_
