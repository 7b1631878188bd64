// The models and datasets a command reads from its flags: loaded with the kind of file
// checked (a dataset given as a model, pooled habits given as per-operator ones), their
// dimensions checked against the data's, and a warning when a model was trained on
// another world than the one it is asked to score. Every mismatch names the flags.
#ifndef HPN_TOOL_MODEL_FLAGS_H_
#define HPN_TOOL_MODEL_FLAGS_H_

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "flags.h"
#include "hpn/dataset.h"
#include "hpn/episode_stream.h"
#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/flows/flow_model.h"
#include "hpn/models/habits/habit_model.h"
#include "hpn/models/model_io.h"

namespace hpn::cli {

enum class HabitKind { kPerOperator, kPooled };

Dataset ReadDatasetFlag(const Flags& flags, const std::string& flag, const std::string& path);

// --max-memory (default 256M): how much of --data a streaming command reads at once.
void AddMaxMemoryFlag(Flags& flags, std::string* text);
int64_t MaxMemoryFlag(const Flags& flags, const std::string& text);
// --flag's file as an EpisodeStream (a model file given instead is a UsageError).
std::unique_ptr<EpisodeStream> OpenStreamFlag(const Flags& flags, const std::string& flag, const std::string& path);
models::DynamicsModel LoadDynamicsFlag(const Flags& flags, const std::string& flag, const std::string& path);
models::HabitModel LoadHabitsFlag(const Flags& flags, const std::string& flag, const std::string& path, HabitKind kind);
models::FlowModel LoadFlowFlag(const Flags& flags, const std::string& flag, const std::string& path);
// A state prior of hpn train state-prior for the data (none when --flag is not given or is "none"): its
// dimension checked against the data's states, one warning line when it was fitted on
// another world.
std::optional<densities::StateDensity> LoadStatePriorFlag(const Flags& flags, const std::string& flag,
                                                       const std::string& path, const DatasetMetadata& data);

// UsageError unless f maps the data's state and action (and the habits its state,
// command and action, and know its operators).
void CheckFits(const Flags& flags, const models::DynamicsModel& f, const std::string& model_flag,
               const DatasetMetadata& data, const std::string& data_flag);
void CheckFits(const Flags& flags, const models::HabitModel& g, const std::string& model_flag,
               const DatasetMetadata& data, const std::string& data_flag);

// One line on stderr when the model file records a training world (world, seed,
// operators) other than the data's; silent when it records none.
void WarnIfTrainedElsewhere(const std::string& model_path, const DatasetMetadata& data);

// The training record of a model file (hpn/models/model_io.h).
using models::ModelRecord;

// A figure for a summary line: "%.3f", or "n/a" where it is undefined (NaN, or null in a report).
std::string Figure(double value, const char* format = "%.3f");
std::string Figure(const nlohmann::json& value, const char* format = "%.3f");

}  // namespace hpn::cli

#endif  // HPN_TOOL_MODEL_FLAGS_H_
