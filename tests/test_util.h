// Helpers shared by hpn's tests: a scratch folder and a small arm7 dataset.
#ifndef HPN_TESTS_TEST_UTIL_H_
#define HPN_TESTS_TEST_UTIL_H_

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hpn/dataset.h"
#include "hpn/models/arm7/arm7_world.h"

namespace hpn::testing {

// A fresh folder under the system temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("hpn_test_" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline models::Arm7Options SmallArm7Options() {
  models::Arm7Options o;
  o.num_operators = 3;
  o.num_tasks = 2;
  o.episodes_per_operator_task = 2;
  o.steps_per_episode = 24;
  o.waypoints_per_task = 3;
  return o;
}

inline Dataset SmallArm7Dataset(uint64_t seed = 3) {
  return models::GenerateArm7(SmallArm7Options(), seed);
}

inline std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// Same shapes and bit-identical values, metadata included.
inline bool BitIdentical(const Dataset& a, const Dataset& b) {
  auto same = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    return x.rows() == y.rows() && x.cols() == y.cols() &&
           std::equal(x.data(), x.data() + x.size(), y.data(), [](double p, double q) {
             return std::memcmp(&p, &q, sizeof p) == 0;
           });
  };
  const DatasetMetadata& m = a.metadata;
  const DatasetMetadata& n = b.metadata;
  if (m.world != n.world || m.seed != n.seed || m.dt != n.dt ||
      m.command_level != n.command_level || m.state.names != n.state.names ||
      m.state.units != n.state.units || m.action.names != n.action.names ||
      m.action.units != n.action.units || m.command.names != n.command.names ||
      m.command.units != n.command.units || m.operator_names != n.operator_names ||
      m.task_names != n.task_names || m.world_config_json != n.world_config_json ||
      a.episodes.size() != b.episodes.size()) {
    return false;
  }
  for (size_t i = 0; i < a.episodes.size(); ++i) {
    const Episode& e = a.episodes[i];
    const Episode& f = b.episodes[i];
    if (e.episode_id != f.episode_id || e.operator_id != f.operator_id ||
        e.task_id != f.task_id || e.steps != f.steps || e.phases != f.phases || e.success != f.success ||
        !same(e.states, f.states) || !same(e.actions, f.actions) ||
        !same(e.next_states, f.next_states) || !same(e.commands, f.commands)) {
      return false;
    }
  }
  return true;
}

// A text file's lines, without their '\n', and back.
inline std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

// Replaces comma-separated field `column` of `line`.
inline void SetCsvField(std::string& line, size_t column, const std::string& value) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  fields.at(column) = value;
  line.clear();
  for (size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
}

// Line of a CSV file written from SmallArm7Dataset() that holds row `row` of episode
// `episode` (two comment lines and the header come first; episodes are written in order).
inline size_t SmallArm7CsvLine(int episode, int row) {
  return 3 + static_cast<size_t>(episode) * SmallArm7Options().steps_per_episode + row;
}

}  // namespace hpn::testing

#endif  // HPN_TESTS_TEST_UTIL_H_
