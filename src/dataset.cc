#include "hpn/dataset.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "metadata_json.h"

namespace hpn {

int64_t Dataset::num_transitions() const {
  int64_t total = 0;
  for (const Episode& e : episodes) total += e.num_transitions();
  return total;
}

Transition Dataset::transition(int episode_index, int64_t t) const {
  if (episode_index < 0 || episode_index >= static_cast<int>(episodes.size())) {
    internal::ThrowInvalidArgument(
        "Dataset::transition", "episode_index is " + std::to_string(episode_index) +
                                   ", but must be in [0, " +
                                   std::to_string(episodes.size()) + ").");
  }
  const Episode& e = episodes[episode_index];
  if (t < 0 || t >= e.num_transitions()) {
    internal::ThrowInvalidArgument(
        "Dataset::transition", "t is " + std::to_string(t) + ", but must be in [0, " +
                                   std::to_string(e.num_transitions()) + ").");
  }
  Transition out;
  out.state = e.states.col(t);
  out.action = e.actions.col(t);
  out.next_state = e.next_states.col(t);
  out.command = e.commands.col(t);
  out.operator_id = e.operator_id;
  out.task_id = e.task_id;
  out.episode_id = e.episode_id;
  out.step = e.steps[t];
  out.phase = e.phases[t];
  return out;
}

TransitionTable Dataset::Flatten() const {
  TransitionTableBuilder builder(metadata, num_transitions());
  for (const Episode& e : episodes) builder.Append(e);
  return builder.Finish();
}

int64_t TransitionTable::Bytes() const {
  const auto matrix = [](const Eigen::MatrixXd& m) { return static_cast<int64_t>(m.size() * sizeof(double)); };
  return matrix(states) + matrix(actions) + matrix(next_states) + matrix(commands) +
         static_cast<int64_t>(operator_ids.size() * sizeof(int) + task_ids.size() * sizeof(int) +
                              episode_ids.size() * sizeof(int64_t) + steps.size() * sizeof(int64_t) +
                              phases.size() * sizeof(int));
}

TransitionTableBuilder::TransitionTableBuilder(const DatasetMetadata& metadata, int64_t expected) {
  Reserve(metadata.state.size(), metadata.action.size(), metadata.command.size(), std::max<int64_t>(expected, 0));
}

void TransitionTableBuilder::Reserve(int dz, int da, int du, int64_t columns) {
  table_.states.conservativeResize(dz, columns);
  table_.actions.conservativeResize(da, columns);
  table_.next_states.conservativeResize(dz, columns);
  table_.commands.conservativeResize(du, columns);
  for (auto* ids : {&table_.operator_ids, &table_.task_ids, &table_.phases}) ids->reserve(columns);
  for (auto* ids : {&table_.episode_ids, &table_.steps}) ids->reserve(columns);
}

void TransitionTableBuilder::Append(const Episode& e) {
  const int64_t t = e.num_transitions();
  if (size_ + t > table_.states.cols()) {  // more than expected: grow geometrically
    Reserve(table_.states.rows(), table_.actions.rows(), table_.commands.rows(),
            std::max(size_ + t, 2 * table_.states.cols()));
  }
  table_.states.middleCols(size_, t) = e.states;
  table_.actions.middleCols(size_, t) = e.actions;
  table_.next_states.middleCols(size_, t) = e.next_states;
  table_.commands.middleCols(size_, t) = e.commands;
  table_.operator_ids.insert(table_.operator_ids.end(), t, e.operator_id);
  table_.task_ids.insert(table_.task_ids.end(), t, e.task_id);
  table_.episode_ids.insert(table_.episode_ids.end(), t, e.episode_id);
  table_.steps.insert(table_.steps.end(), e.steps.begin(), e.steps.end());
  table_.phases.insert(table_.phases.end(), e.phases.begin(), e.phases.end());
  size_ += t;
}

TransitionTable TransitionTableBuilder::Finish() {
  if (size_ != table_.states.cols()) {  // fewer than reserved
    Reserve(table_.states.rows(), table_.actions.rows(), table_.commands.rows(), size_);
    for (auto* ids : {&table_.operator_ids, &table_.task_ids, &table_.phases}) ids->shrink_to_fit();
    for (auto* ids : {&table_.episode_ids, &table_.steps}) ids->shrink_to_fit();
  }
  return std::move(table_);
}

TransitionTable TransitionTable::Select(const std::vector<int64_t>& columns) const {
  const int64_t n = static_cast<int64_t>(columns.size());
  TransitionTable out;
  out.states.resize(states.rows(), n);
  out.actions.resize(actions.rows(), n);
  out.next_states.resize(next_states.rows(), n);
  out.commands.resize(commands.rows(), n);
  for (int64_t j = 0; j < n; ++j) {
    const int64_t i = columns[j];
    if (i < 0 || i >= size()) {
      internal::ThrowInvalidArgument("TransitionTable::Select",
                                     "column " + std::to_string(i) + " is outside [0, " +
                                         std::to_string(size()) + ").");
    }
    out.states.col(j) = states.col(i);
    out.actions.col(j) = actions.col(i);
    out.next_states.col(j) = next_states.col(i);
    out.commands.col(j) = commands.col(i);
    out.operator_ids.push_back(operator_ids[i]);
    out.task_ids.push_back(task_ids[i]);
    out.episode_ids.push_back(episode_ids[i]);
    out.steps.push_back(steps[i]);
    out.phases.push_back(phases[i]);
  }
  return out;
}

namespace {

void CheckNames(const NamedDimensions& dims, const std::string& source,
                const std::string& field) {
  if (dims.names.empty()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, field + "_names"},
                       "no " + field + " dimensions are named");
  }
  if (dims.units.size() != dims.names.size()) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, field + "_units"},
                       std::to_string(dims.units.size()) + " units for " +
                           std::to_string(dims.names.size()) + " " + field +
                           " dimensions");
  }
}

void CheckField(const Eigen::MatrixXd& values, int expected_rows, int64_t expected_cols,
                const std::string& source, const std::string& field,
                int64_t episode_id) {
  if (values.rows() != expected_rows || values.cols() != expected_cols) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch,
                       {source, field, episode_id, std::nullopt},
                       "shape is (" + std::to_string(values.cols()) + ", " +
                           std::to_string(values.rows()) + "), expected (" +
                           std::to_string(expected_cols) + ", " +
                           std::to_string(expected_rows) + ")",
                       "the metadata names " + std::to_string(expected_rows) +
                           " dimensions");
  }
  for (int64_t t = 0; t < values.cols(); ++t) {
    for (int i = 0; i < values.rows(); ++i) {
      if (!std::isfinite(values(i, t))) {
        throw DatasetError(DatasetErrorKind::kNonFinite, {source, field, episode_id, t},
                           "column " + std::to_string(i) + " is " +
                               internal::FormatValue(values(i, t)),
                           "remove or repair the transition; hpn never scores NaN or Inf");
      }
      if (std::abs(values(i, t)) > kMaxPhysicalMagnitude) {
        throw DatasetError(DatasetErrorKind::kOutOfRange, {source, field, episode_id, t},
                           "column " + std::to_string(i) + " is " + internal::FormatValue(values(i, t)) +
                               ", beyond the physical range |x| <= 1e6 (in the dimension's unit)",
                           "check the unit the file was written in, or repair the transition");
      }
    }
  }
}

// Steps order the transitions of an episode in time: a repeated or backward step means
// rows were duplicated or shuffled, and multistep rollouts would chain the wrong states.
void CheckSteps(const Episode& e, const std::string& source) {
  for (size_t t = 1; t < e.steps.size(); ++t) {
    if (e.steps[t] <= e.steps[t - 1]) {
      throw DatasetError(DatasetErrorKind::kCorrupted,
                         {source, "steps", e.episode_id, static_cast<int64_t>(t)},
                         "step " + std::to_string(e.steps[t]) + " follows step " +
                             std::to_string(e.steps[t - 1]) +
                             ", but steps must increase strictly within an episode",
                         "sort the episode's transitions by step and drop repeated ones");
    }
  }
}

// A phase is the index of the task's current waypoint. The fingerprint readout sizes and
// indexes its features by phase, so a negative phase would index out of bounds and a
// huge one allocate a huge table; a phase past the task's waypoints is no waypoint at all.
// `waypoints` is the task's count from world_config, when the file records it.
void CheckPhases(const Episode& e, std::optional<int> waypoints, const std::string& source) {
  for (size_t t = 0; t < e.phases.size(); ++t) {
    const int phase = e.phases[t];
    if (phase < 0 || (waypoints && phase >= *waypoints)) {
      throw DatasetError(
          DatasetErrorKind::kUnknownId, {source, "phases", e.episode_id, static_cast<int64_t>(t)},
          "phase " + std::to_string(phase) +
              (phase < 0 ? " is negative"
                         : " is not among the " + std::to_string(*waypoints) +
                               " waypoints of task " + std::to_string(e.task_id) +
                               " in world_config"),
          waypoints && *waypoints > 0
              ? "a phase is a waypoint index, 0.." + std::to_string(*waypoints - 1)
              : "a phase is a waypoint index, 0 or more");
    }
  }
}

void CheckObservations(const ObservationMetadata& o, const std::string& source) {
  if (o.empty()) return;
  const auto fail = [&](const std::string& field, const std::string& what) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch, {source, field}, what);
  };
  for (size_t i = 0; i < o.cameras.size(); ++i) {
    if (o.cameras[i].empty() || o.cameras[i].find('/') != std::string::npos) {
      fail("cameras", "camera " + std::to_string(i) + " is '" + o.cameras[i] + "': a camera name is non-empty, without '/'");
    }
    if (std::find(o.cameras.begin(), o.cameras.begin() + i, o.cameras[i]) != o.cameras.begin() + i) {
      fail("cameras", "camera '" + o.cameras[i] + "' is named twice");
    }
  }
  // 4096 px a side is far beyond what hpn renders; a corrupted size must not size an allocation.
  if (o.image_height < 1 || o.image_width < 1 || o.image_height > 4096 || o.image_width > 4096) {
    fail("image_height", "frames are " + std::to_string(o.image_height) + " x " + std::to_string(o.image_width) +
                             " px, but must be 1..4096 a side");
  }
  if (o.nuisance_names.empty()) fail("nuisance_names", "the file names no nuisance parameters for its frames");
}

}  // namespace

void CheckUniqueEpisodeIds(const Dataset& dataset, const std::string& source, const std::string& why) {
  std::set<int64_t> ids;
  for (const Episode& e : dataset.episodes) {
    if (!ids.insert(e.episode_id).second) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, "episode_id", e.episode_id, std::nullopt},
                         "two episodes have this id, " + why, "give every episode its own id");
    }
  }
}

namespace {

// Every mask names episodes of the dataset, each once; with masks, episode ids must be
// unique (a mask names episodes by id).
void CheckMasks(const Dataset& dataset, const std::string& source) {
  if (dataset.metadata.masks.empty()) return;
  CheckUniqueEpisodeIds(dataset, source, "so a mask naming it is ambiguous");
  std::set<int64_t> ids;
  for (const Episode& e : dataset.episodes) ids.insert(e.episode_id);
  for (const auto& [name, members] : dataset.metadata.masks) {
    if (name.empty() || name.find('/') != std::string::npos) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source, "mask/" + name},
                         "a mask's name must be non-empty and without '/'");
    }
    std::set<int64_t> seen;
    for (const int64_t id : members) {
      if (!ids.count(id)) {
        throw DatasetError(DatasetErrorKind::kUnknownId, {source, "mask/" + name, id, std::nullopt},
                           "the mask names episode " + std::to_string(id) + ", which the dataset does not have");
      }
      if (!seen.insert(id).second) {
        throw DatasetError(DatasetErrorKind::kCorrupted, {source, "mask/" + name, id, std::nullopt},
                           "the mask names the episode twice");
      }
    }
  }
}

}  // namespace

void ValidateMetadata(const DatasetMetadata& m, const std::string& source) {
  if (m.format_version < 1 || m.format_version > kDatasetFormatVersion) {
    throw DatasetError(DatasetErrorKind::kWrongFormat, {source, "format_version"},
                       "format version " + std::to_string(m.format_version) +
                           " is not supported (this hpn reads 1.." +
                           std::to_string(kDatasetFormatVersion) + ")",
                       "upgrade hpn to read newer files");
  }
  CheckNames(m.state, source, "state");
  CheckNames(m.action, source, "action");
  CheckNames(m.command, source, "command");
  CheckObservations(m.observations, source);
  if (m.operator_names.empty()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, "operator_names"},
                       "the dataset names no operators");
  }
  if (m.task_names.empty()) {
    throw DatasetError(DatasetErrorKind::kMissingField, {source, "task_names"},
                       "the dataset names no tasks");
  }
  if (!(m.dt > 0.0) || !std::isfinite(m.dt)) {
    throw DatasetError(DatasetErrorKind::kNonFinite, {source, "dt"},
                       "dt is " + internal::FormatValue(m.dt) + ", but must be positive");
  }
}

EpisodeValidator::EpisodeValidator(const DatasetMetadata& metadata, std::string source)
    : metadata_(metadata), source_(std::move(source)), waypoints_(internal::TaskWaypointCounts(metadata.world_config_json)) {}

void EpisodeValidator::Check(const Episode& e) const {
  const DatasetMetadata& m = metadata_;
  const std::string& source = source_;
  if (e.operator_id < 0 || e.operator_id >= m.num_operators()) {
    throw DatasetError(DatasetErrorKind::kUnknownId,
                       {source, "operator_id", e.episode_id, std::nullopt},
                       "operator id " + std::to_string(e.operator_id) +
                           " is not among the " + std::to_string(m.num_operators()) +
                           " operators of the metadata");
  }
  if (e.task_id < 0 || e.task_id >= m.num_tasks()) {
    throw DatasetError(DatasetErrorKind::kUnknownId,
                       {source, "task_id", e.episode_id, std::nullopt},
                       "task id " + std::to_string(e.task_id) + " is not among the " +
                           std::to_string(m.num_tasks()) + " tasks of the metadata");
  }
  const int64_t t = e.num_transitions();
  if (t == 0) {
    throw DatasetError(DatasetErrorKind::kEmptyFile,
                       {source, "states", e.episode_id, std::nullopt},
                       "the episode has no transitions");
  }
  CheckField(e.states, m.state.size(), t, source, "states", e.episode_id);
  CheckField(e.actions, m.action.size(), t, source, "actions", e.episode_id);
  CheckField(e.next_states, m.state.size(), t, source, "next_states", e.episode_id);
  CheckField(e.commands, m.command.size(), t, source, "commands", e.episode_id);
  if (static_cast<int64_t>(e.steps.size()) != t) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch,
                       {source, "steps", e.episode_id, std::nullopt},
                       std::to_string(e.steps.size()) + " steps for " +
                           std::to_string(t) + " transitions");
  }
  if (static_cast<int64_t>(e.phases.size()) != t) {
    throw DatasetError(DatasetErrorKind::kDimensionMismatch,
                       {source, "phases", e.episode_id, std::nullopt},
                       std::to_string(e.phases.size()) + " phases for " +
                           std::to_string(t) + " transitions");
  }
  CheckSteps(e, source);
  CheckPhases(e, e.task_id < static_cast<int>(waypoints_.size()) ? waypoints_[e.task_id] : std::nullopt, source);
}

void ValidateDataset(const Dataset& dataset, const std::string& source) {
  ValidateMetadata(dataset.metadata, source);
  if (dataset.episodes.empty()) {
    throw DatasetError(DatasetErrorKind::kEmptyFile, {source, "data"},
                       "the dataset has no episodes");
  }
  const EpisodeValidator validator(dataset.metadata, source);
  for (const Episode& e : dataset.episodes) validator.Check(e);
  CheckMasks(dataset, source);
}

}  // namespace hpn
