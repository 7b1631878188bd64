// hpn/robomimic_import.h: a robomimic dataset (HDF5) as an hpn dataset.
//
// robomimic's layout: /data (attrs env_args, total) holds demo_<N> groups (attr
// num_samples) with actions (T, A), obs/<key> and next_obs/<key> arrays (T, ...), and
// /mask/<filter key> lists subsets of demo names. The import maps
//
//   z   the concatenation of the --state keys, each a path in a demo group
//       ("obs/robot0_joint_pos"), flattened per step (a (T, 3, 2) key gives 6 values)
//   z'  the same keys under next_obs/ where every demo has them; otherwise the
//       following step's z (each demo then gives T - 1 transitions)
//   a   actions
//   u   the concatenation of the --command keys; hpn's habit models need a command
//       (g reads [z; u]), so a file without one takes `constant_command`: u = [1] at
//       every step, a habit of z alone
//   operator   a demo attribute (string or integer), a JSON map {demo: operator}, or
//       the robomimic filter keys that contain a given text (its multi-operator
//       datasets keep the operators as masks: "better_operator_1", ...): each demo in
//       exactly one of them; or one operator for all. Operators are numbered in order of
//       their names, numerically where every name is an integer
//   episode    N of demo_<N>; masks carry over as the dataset's masks
//
// Values may be float32 or float64 (read as float64); every check of hpn's readers
// applies (ValidateDataset), and errors name the file, the demo's episode and the key.
//
//   RobomimicImport options;  options.state_keys = {"obs/robot0_joint_pos"};
//   Dataset d = ImportRobomimic("low_dim.hdf5", options);
#ifndef HPN_ROBOMIMIC_IMPORT_H_
#define HPN_ROBOMIMIC_IMPORT_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/dataset.h"

namespace hpn {

// The world an imported dataset records (DatasetMetadata::world): metadata only.
inline constexpr char kRobomimicWorldName[] = "robomimic";

struct RobomimicImport {
  std::vector<std::string> state_keys;    // at least one
  std::vector<std::string> command_keys;  // empty: the constant command
  // Where the operator comes from; at most one is set (none: one operator, "operator0").
  std::string operator_attribute;                    // a demo group's attribute
  std::map<std::string, std::string> operator_map;   // demo name -> operator name
  std::string operator_mask_contains;                // filter keys containing this text
  // Seconds per step; unset: 1 / env_args.env_kwargs.control_freq (robosuite's), and an
  // error where the file has neither.
  std::optional<double> dt;

  nlohmann::json ToJson() const;
};

// Where operators come from, as text (hpn import robomimic's --operator-from, Python's
// operator_from): "mask:TEXT" for the filter keys containing TEXT, else a demo
// attribute's name. Throws std::invalid_argument for an empty text.
void SetOperatorSource(RobomimicImport* options, const std::string& text);

// Throws DatasetError (file, field, episode) for what cannot be imported, and
// std::invalid_argument for options that contradict each other.
Dataset ImportRobomimic(const std::filesystem::path& path, const RobomimicImport& options);

}  // namespace hpn

#endif  // HPN_ROBOMIMIC_IMPORT_H_
