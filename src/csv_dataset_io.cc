// CSV reader and writer for the layout documented in hpn/dataset_io.h.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/episode_stream.h"
#include "episode_streams.h"
#include "hpn/internal/comma_list.h"
#include "metadata_json.h"

namespace hpn {

namespace {

constexpr std::string_view kMagic = internal::kCsvDatasetMagic;
constexpr std::string_view kMetadataPrefix = "# metadata=";
constexpr const char* kIdColumns[] = {"episode", "operator", "task", "step", "phase"};

// Version 2 added the `success` column (1, 0, or empty where the world records none).
int NumIdColumns(int version) { return version >= 2 ? 6 : 5; }

std::vector<std::string> HeaderColumns(const DatasetMetadata& m, int version = kDatasetFormatVersion) {
  std::vector<std::string> columns(std::begin(kIdColumns), std::end(kIdColumns));
  if (version >= 2) columns.push_back("success");
  for (const auto& n : m.state.names) columns.push_back("state." + n);
  for (const auto& n : m.action.names) columns.push_back("action." + n);
  for (const auto& n : m.state.names) columns.push_back("next_state." + n);
  for (const auto& n : m.command.names) columns.push_back("command." + n);
  return columns;
}

// Shortest text that parses back to the same double.
void AppendDouble(std::string& line, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
}

template <typename T>
void AppendInteger(std::string& line, T value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  line.append(buffer, result.ptr);
}

void WriteRows(const Dataset& d, std::ostream& out) {
  out << kMagic << kDatasetFormatVersion << "\n";
  DatasetMetadata written = d.metadata;  // a file read at an older version is written at this one
  written.format_version = kDatasetFormatVersion;
  out << kMetadataPrefix << internal::MetadataToJson(written).dump() << "\n";
  const std::vector<std::string> columns = HeaderColumns(d.metadata);
  for (size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << "\n";
  std::string line;
  for (const Episode& e : d.episodes) {
    for (int64_t t = 0; t < e.num_transitions(); ++t) {
      line.clear();
      AppendInteger(line, e.episode_id);
      line += ',';
      AppendInteger(line, e.operator_id);
      line += ',';
      AppendInteger(line, e.task_id);
      line += ',';
      AppendInteger(line, e.steps[t]);
      line += ',';
      AppendInteger(line, e.phases[t]);
      line += ',';
      if (e.success) line += *e.success ? '1' : '0';
      for (const Eigen::MatrixXd* field : {&e.states, &e.actions, &e.next_states, &e.commands}) {
        for (int i = 0; i < field->rows(); ++i) {
          line += ',';
          AppendDouble(line, (*field)(i, t));
        }
      }
      line += '\n';
      out << line;
    }
  }
}

// For decimal text that from_chars matched but found out of range: whether it is
// too large (|x| >= 1) rather than too small, from the position of its first non-zero
// digit and its exponent (e.g. "1e999", "0.001e-400", "1000...0" with 400 digits).
bool IsLargeMagnitude(std::string_view text) {
  size_t i = (!text.empty() && text[0] == '-') ? 1 : 0;
  int64_t magnitude = 0;  // decimal exponent of the first non-zero digit, before 'e'
  bool seen_digit = false, after_point = false;
  for (; i < text.size() && text[i] != 'e' && text[i] != 'E'; ++i) {
    if (text[i] == '.') {
      after_point = true;
    } else if (seen_digit) {
      if (!after_point) ++magnitude;
    } else if (text[i] != '0') {
      seen_digit = true;
      if (after_point) --magnitude;  // "0.5" is 5e-1
    } else if (after_point) {
      --magnitude;
    }
  }
  int64_t exponent = 0;
  if (i + 1 < text.size()) {
    const bool negative = text[i + 1] == '-';
    for (size_t j = i + (negative || text[i + 1] == '+' ? 2 : 1); j < text.size(); ++j) {
      exponent = std::min<int64_t>(exponent * 10 + (text[j] - '0'), int64_t{1} << 40);
    }
    if (negative) exponent = -exponent;
  }
  return magnitude + exponent >= 0;
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  // Opens the file and reads its first three lines: the magic and version, the
  // metadata, the header.
  void Start() {
    in_.open(source_, std::ios::binary);
    if (!in_) throw DatasetError(DatasetErrorKind::kIo, {source_}, "cannot open for reading");
    std::string line;
    if (!NextLine(line)) {
      throw DatasetError(DatasetErrorKind::kEmptyFile, {source_}, "the file is empty");
    }
    if (!line.starts_with(kMagic)) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, At("", line_),
                         "not an hpn dataset CSV (the first line must start with '" +
                             std::string(kMagic) + "')");
    }
    version_ = ParseInteger<int>(std::string_view(line).substr(kMagic.size()), "format_version");
    if (version_ < 1 || version_ > kDatasetFormatVersion) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, At("format_version", line_),
                         "format version " + std::to_string(version_) +
                             " is not supported (this hpn reads 1.." +
                             std::to_string(kDatasetFormatVersion) + ")",
                         "upgrade hpn to read newer files");
    }
    if (!NextLine(line) || !line.starts_with(kMetadataPrefix)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At("metadata", line_),
                         "the second line must be '" + std::string(kMetadataPrefix) +
                             "{...}'");
    }
    nlohmann::json metadata = nlohmann::json::parse(
        std::string_view(line).substr(kMetadataPrefix.size()), nullptr, false);
    if (metadata.is_discarded()) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At("metadata", line_),
                         "the metadata line is not valid JSON");
    }
    metadata_ = internal::MetadataFromJson(metadata, source_);
    if (metadata_.format_version != version_) {
      throw DatasetError(DatasetErrorKind::kWrongFormat, At("format_version", line_),
                         "the metadata's version disagrees with the first line");
    }
    const DatasetMetadata& m = metadata_;
    if (!NextLine(line)) {
      throw DatasetError(DatasetErrorKind::kMissingField, At("header", line_),
                         "the header line is missing");
    }
    expected_ = HeaderColumns(m, version_);
    const std::vector<std::string_view> header = hpn::internal::SplitCommaList(line);
    for (size_t i = 0; i < expected_.size(); ++i) {
      if (i >= header.size() || header[i] != expected_[i]) {
        throw DatasetError(
            i >= header.size() ? DatasetErrorKind::kMissingField
                               : DatasetErrorKind::kDimensionMismatch,
            At(expected_[i], line_),
            i >= header.size() ? "column is missing from the header"
                               : "header column " + std::to_string(i) + " is '" +
                                     std::string(header[i]) + "'",
            "the metadata's dimension names fix the columns");
      }
    }
    if (header.size() != expected_.size()) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, At("header", line_),
                         "the header has " + std::to_string(header.size()) +
                             " columns, the metadata implies " +
                             std::to_string(expected_.size()));
    }
    waypoints_ = internal::TaskWaypointCounts(m.world_config_json);
  }

  const DatasetMetadata& metadata() const { return metadata_; }

  // The whole file: an episode's rows may lie anywhere in it.
  Dataset Read() {
    Start();
    Dataset d;
    d.metadata = metadata_;
    std::vector<Rows> episodes;
    std::map<int64_t, size_t> index_of;
    std::string line;
    while (NextLine(line)) {
      if (line.empty()) continue;
      const std::vector<std::string_view> fields = Fields(line);
      const int64_t episode_id = ParseInteger<int64_t>(fields[0], "episode");
      auto [it, added] = index_of.try_emplace(episode_id, episodes.size());
      if (added) episodes.emplace_back();
      AddRow(fields, episode_id, added, &episodes[it->second]);
    }
    if (episodes.empty()) {
      throw DatasetError(DatasetErrorKind::kEmptyFile, {source_},
                         "the file has a header but no transitions");
    }
    for (Rows& rows : episodes) d.episodes.push_back(Finish(rows));
    return d;
  }

  // The next episode of a file whose episodes' rows are contiguous (the writer's
  // order); nullopt after the last. Start() first.
  std::optional<Episode> NextEpisode() {
    Rows rows;
    std::optional<int64_t> current;
    std::string line;
    while (pending_ || NextLine(line)) {
      if (pending_) {
        line = std::move(*pending_);
        pending_.reset();
      }
      if (line.empty()) continue;
      const std::vector<std::string_view> fields = Fields(line);
      const int64_t episode_id = ParseInteger<int64_t>(fields[0], "episode");
      if (current && episode_id != *current) {
        pending_ = std::move(line);  // the next episode's first row
        break;
      }
      if (!current) {
        if (!finished_.insert(episode_id).second) {
          throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "episode", episode_id, line_},
                             "the episode's rows are not contiguous: it appeared before another episode",
                             "sort the file's rows by episode (hpn's CSV writer does), or read it whole");
        }
        current = episode_id;
      }
      AddRow(fields, episode_id, rows.episode.steps.empty(), &rows);
    }
    if (!current) {
      if (finished_.empty()) {
        throw DatasetError(DatasetErrorKind::kEmptyFile, {source_},
                           "the file has a header but no transitions");
      }
      return std::nullopt;
    }
    return Finish(rows);
  }

 private:
  // Rows of one episode while they are read: per row state, action, next_state, command.
  struct Rows {
    Episode episode;
    std::vector<double> values;
  };

  std::vector<std::string_view> Fields(const std::string& line) const {
    std::vector<std::string_view> fields = hpn::internal::SplitCommaList(line);
    if (fields.size() != expected_.size()) {
      throw DatasetError(DatasetErrorKind::kDimensionMismatch, At("", line_),
                         "the row has " + std::to_string(fields.size()) +
                             " fields, the header " + std::to_string(expected_.size()),
                         "the file may be truncated");
    }
    return fields;
  }

  // One row into its episode's rows (`first`: the episode's first row).
  void AddRow(const std::vector<std::string_view>& fields, int64_t episode_id, bool first, Rows* rows) {
    const DatasetMetadata& m = metadata_;
    // Ids and order are checked per row, so the error names this line and its column;
    // ValidateDataset checks them again for in-memory and HDF5 data.
    const int operator_id = ParseId(fields[1], "operator", m.num_operators(), "operators");
    const int task_id = ParseId(fields[2], "task", m.num_tasks(), "tasks");
    Episode& e = rows->episode;
    if (first) {
      e.episode_id = episode_id;
      e.operator_id = operator_id;
      e.task_id = task_id;
    }
    CheckSameWithinEpisode(operator_id, e.operator_id, "operator", episode_id);
    CheckSameWithinEpisode(task_id, e.task_id, "task", episode_id);
    const int64_t step = ParseInteger<int64_t>(fields[3], "step");
    if (!e.steps.empty() && step <= e.steps.back()) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "step", episode_id, line_},
                         "step " + std::to_string(step) + " follows step " +
                             std::to_string(e.steps.back()) +
                             ", but steps must increase strictly within an episode",
                         "sort the episode's rows by step and drop repeated ones");
    }
    e.steps.push_back(step);
    const int phase = ParseInteger<int>(fields[4], "phase");
    const std::optional<int> limit =
        task_id < static_cast<int>(waypoints_.size()) ? waypoints_[task_id] : std::nullopt;
    if (phase < 0 || (limit && phase >= *limit)) {
      throw DatasetError(DatasetErrorKind::kUnknownId, {source_, "phase", episode_id, line_},
                         "phase " + std::to_string(phase) +
                             (phase < 0 ? " is negative"
                                        : " is not among the " + std::to_string(*limit) +
                                              " waypoints of task " + std::to_string(task_id) +
                                              " in world_config"),
                         "a phase is a waypoint index of the row's task");
    }
    e.phases.push_back(phase);
    if (version_ >= 2) {
      const std::optional<bool> success = ParseSuccess(fields[5]);
      if (e.steps.size() > 1 && success != e.success) {
        throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "success", episode_id, line_},
                           "the success differs from the episode's first row",
                           "success is one value per episode: repeat it on every row");
      }
      e.success = success;
    }
    const int ids = NumIdColumns(version_);
    for (size_t c = ids; c < expected_.size(); ++c) rows->values.push_back(ParseDouble(fields[c], expected_[c]));
  }

  // The episode's matrices from its rows' values.
  Episode Finish(Rows& rows) const {
    const DatasetMetadata& m = metadata_;
    const int dz = m.state.size(), da = m.action.size(), du = m.command.size();
    Episode& e = rows.episode;
    const int64_t t = static_cast<int64_t>(e.steps.size());
    const Eigen::Map<const Eigen::MatrixXd> all(rows.values.data(), 2 * dz + da + du, t);
    e.states = all.topRows(dz);
    e.actions = all.middleRows(dz, da);
    e.next_states = all.middleRows(dz + da, dz);
    e.commands = all.bottomRows(du);
    return std::move(e);
  }

  std::optional<bool> ParseSuccess(std::string_view field) const {
    if (field.empty()) return std::nullopt;
    if (field == "0" || field == "1") return field == "1";
    throw DatasetError(DatasetErrorKind::kCorrupted, At("success", line_),
                       "'" + std::string(field) + "' is not 1, 0 or empty");
  }

  bool NextLine(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++line_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }

  FileLocation At(const std::string& field, int64_t line) const {
    return {source_, field, std::nullopt, line};
  }

  template <typename T>
  T ParseInteger(std::string_view text, const std::string& field) const {
    T value{};
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec == std::errc::result_out_of_range &&
        result.ptr == text.data() + text.size()) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field, line_),
                         "'" + std::string(text) + "' is outside the range of a " +
                             std::to_string(8 * sizeof(T)) + "-bit integer");
    }
    if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field, line_),
                         "'" + std::string(text) + "' is not an integer");
    }
    return value;
  }

  // An operator or task id, which must index the metadata's `count` names.
  int ParseId(std::string_view text, const std::string& field, int count,
              const std::string& what) const {
    const int id = ParseInteger<int>(text, field);
    if (id < 0 || id >= count) {
      throw DatasetError(DatasetErrorKind::kUnknownId, At(field, line_),
                         field + " id " + std::to_string(id) + " is not among the " +
                             std::to_string(count) + " " + what + " of the metadata",
                         "ids index the metadata's " + field + "_names");
    }
    return id;
  }

  void CheckSameWithinEpisode(int id, int first, const std::string& field,
                              int64_t episode_id) const {
    if (id != first) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {source_, field, episode_id, line_},
                         field + " id " + std::to_string(id) + " differs from the " +
                             std::to_string(first) + " of the episode's first row",
                         "an episode has one operator and one task");
    }
  }

  double ParseDouble(std::string_view text, const std::string& field) const {
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto result = std::from_chars(text.data(), end, value);
    if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
      if (IsLargeMagnitude(text)) {
        throw DatasetError(DatasetErrorKind::kNonFinite, At(field, line_),
                           "'" + std::string(text) +
                               "' overflows a double (|x| > 1.8e308) and would read as Inf",
                           "remove or repair the transition; hpn never scores NaN or Inf");
      }
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field, line_),
                         "'" + std::string(text) +
                             "' underflows a double (0 < |x| < 4.9e-324)",
                         "write 0 or a representable value");
    }
    if (result.ec != std::errc() || result.ptr != end) {
      throw DatasetError(DatasetErrorKind::kCorrupted, At(field, line_),
                         "'" + std::string(text) + "' is not a number");
    }
    if (!std::isfinite(value)) {
      throw DatasetError(DatasetErrorKind::kNonFinite, At(field, line_),
                         "'" + std::string(text) + "' is non-finite (NaN or Inf)",
                         "remove or repair the transition; hpn never scores NaN or Inf");
    }
    return value;
  }

  std::string source_;
  std::ifstream in_;
  int64_t line_ = 0;
  int version_ = 0;
  DatasetMetadata metadata_;
  std::vector<std::string> expected_;                // the header's columns
  std::vector<std::optional<int>> waypoints_;        // per task, from world_config
  std::optional<std::string> pending_;               // NextEpisode: the next episode's first row
  std::set<int64_t> finished_;                       // NextEpisode: the episodes already read
};

}  // namespace

void WriteCsvDataset(const Dataset& dataset, const std::filesystem::path& path) {
  ValidateDataset(dataset, path.string());
  CheckUniqueEpisodeIds(dataset, path.string(), "which the file could not tell apart when read back");
  WriteTextFileAtomically(path, [&](std::ostream& out) { WriteRows(dataset, out); });
}

namespace {

void CheckReadable(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "no such file");
  }
  internal::RefuseModelFile(path);
}

// The file's lines (a last line without its newline too), counted a block at a time.
int64_t CountLines(const std::string& source) {
  std::ifstream in(source, std::ios::binary);
  std::vector<char> block(1 << 20);
  int64_t lines = 0;
  char last = '\n';
  while (in.read(block.data(), static_cast<std::streamsize>(block.size())) || in.gcount() > 0) {
    lines += std::count(block.begin(), block.begin() + in.gcount(), '\n');
    last = block[in.gcount() - 1];
  }
  return lines + (last != '\n' ? 1 : 0);
}

class CsvEpisodeStream final : public EpisodeStream {
 public:
  explicit CsvEpisodeStream(const std::string& source)
      : EpisodeStream(source), reader_(source), rows_(std::max<int64_t>(CountLines(source) - 3, 0)) {
    reader_.Start();
    ValidateMetadata(reader_.metadata(), source);
  }
  const DatasetMetadata& metadata() const override { return reader_.metadata(); }
  // The data rows, counted when the stream opened (a blank line counts as one: the table
  // then shrinks once when it is finished).
  std::optional<int64_t> num_transitions() const override { return rows_; }

 private:
  std::optional<Episode> ReadNext() override { return reader_.NextEpisode(); }

  Reader reader_;
  int64_t rows_;
};

}  // namespace

Dataset ReadCsvDataset(const std::filesystem::path& path) {
  CheckReadable(path);
  const std::string source = path.string();
  Dataset dataset = Reader(source).Read();
  ValidateDataset(dataset, source);
  return dataset;
}

namespace internal {

std::unique_ptr<EpisodeStream> OpenCsvEpisodeStream(const std::filesystem::path& path) {
  CheckReadable(path);
  return std::make_unique<CsvEpisodeStream>(path.string());
}

}  // namespace internal

}  // namespace hpn
