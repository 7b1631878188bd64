#include "flags.h"

#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <iostream>

#include "hpn/atomic_file.h"
#include "hpn/internal/comma_list.h"
#include "hpn/studies/seeded_runs.h"

namespace hpn::cli {

namespace {

std::string FlagName(const std::string& names) { return names.substr(0, names.find(',')); }

// Whether both paths name one existing file: the same device and inode, links followed.
bool IsSameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (a.empty() || b.empty() || ::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

Flags::Flags(std::string command, std::string synopsis) : command_(std::move(command)), synopsis_(std::move(synopsis)) {
  SetCurrentCommand(command_);
}

void Flags::Map(const std::string& name, const std::string& field) {
  const std::string flag = FlagName(name);
  std::string derived = flag;
  for (char& c : derived) c = c == '-' ? '_' : c;
  flag_of_field_[derived] = flag;
  flag_of_field_[flag] = flag;
  if (!field.empty()) flag_of_field_[field] = flag;
}

Flags& Flags::Switch(const std::string& names, const std::string& help) {
  options_.add_options()(names.c_str(), help.c_str());
  return *this;
}

Flags& Flags::Positional(const std::string& name) {
  positional_.add(name.c_str(), 1);
  return *this;
}

bool Flags::Parse(const Args& args) {
  options_.add_options()("threads", po::value<int>(&threads_),
                         "threads to use (default: HPN_NUM_THREADS, else all cores); results do not depend on it");
  options_.add_options()("help,h", "show this help");
  try {
    po::command_line_parser parser(args);
    // No allow_guessing: an abbreviation is an unknown flag, not a guess at one.
    parser.options(options_).positional(positional_).style(po::command_line_style::default_style &
                                                           ~po::command_line_style::allow_guessing);
    po::store(parser.run(), values_);
    if (values_.count("help")) {
      std::cout << "usage: hpn " << command_ << " " << synopsis_ << "\n\n" << options_ << "\n";
      return false;
    }
    po::notify(values_);
  } catch (const po::error& e) {
    Fail(e.what());
  }
  for (const auto& convert : conversions_) convert();
  Map("threads", "");
  Check([&] { thread_limit_ = std::make_unique<ThreadLimit>(Given("threads") ? threads_ : DefaultThreadCount()); });
  return true;
}

uint64_t Flags::ParseUnsigned(const std::string& name, const std::string& text) const {
  uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end) {
    Fail("--" + FlagName(name) + " must be a non-negative integer, not '" + text + "'");
  }
  return value;
}

void Flags::Fail(const std::string& message) const { throw UsageError{command_, message}; }

void Flags::FailOn(const ArgumentError& e) const {
  const auto it = flag_of_field_.find(e.argument());
  Fail(it != flag_of_field_.end() ? "--" + it->second + " " + e.detail() : e.message());
}

std::string Flags::ValueOf(const std::string& name) const {
  if (!Given(name)) return "";
  const auto* text = boost::any_cast<std::string>(&values_[name].value());
  return text != nullptr ? *text : "";
}

void Flags::CheckOutput(const std::string& flag, const std::string& path) const {
  try {
    CheckOutputPath(path);
  } catch (const DatasetError& e) {
    Fail("--" + flag + ": " + e.what());
  }
  if (IsStandardOutput(path)) return;
  // Any other flag's value that names the same file (through links, hard links or
  // another spelling of the path) is a file this command reads, or another output:
  // writing there would destroy the input, or one output the other.
  for (const auto& [name, value] : values_) {
    const auto* text = boost::any_cast<std::string>(&value.value());
    if (name == flag || text == nullptr || !IsSameFile(path, *text)) continue;
    Fail("--" + flag + " and --" + name + " name the same file ('" + *text +
         "'): an output must not overwrite the command's input or another output");
  }
}

std::FILE* Flags::SummaryStream(const std::string& out) { return IsStandardOutput(out) ? stderr : stdout; }

std::vector<int> ParseIntList(const Flags& flags, const std::string& flag, const std::string& text, int min_value) {
  std::vector<int> values;
  if (text.empty() || text == "none") return values;
  for (std::string_view part : hpn::internal::SplitCommaList(text)) {
    int value = 0;
    const auto [ptr, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || error != std::errc() || ptr != part.data() + part.size()) {
      flags.Fail("--" + flag + " must be a comma-separated list of integers, not '" + text + "'");
    }
    if (value < min_value) {
      flags.Fail("--" + flag + " values must be at least " + std::to_string(min_value) + ", not " +
                 std::to_string(value));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<int> ParseIndexRanges(const Flags& flags, const std::string& flag, const std::string& text, int count) {
  std::vector<int> indices;
  if (text.empty() || text == "all") {
    for (int i = 0; i < count; ++i) indices.push_back(i);
    return indices;
  }
  const auto fail = [&] {
    flags.Fail("--" + flag + " must list indices or ranges a-b in [0, " + std::to_string(count) + "), not '" + text + "'");
  };
  const auto parse = [&](std::string_view part) {
    int value = 0;
    const auto [ptr, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || error != std::errc() || ptr != part.data() + part.size() || value < 0 || value >= count) fail();
    return value;
  };
  for (std::string_view part : hpn::internal::SplitCommaList(text)) {
    const size_t dash = part.find('-');
    const int first = parse(part.substr(0, dash));
    const int last = dash == std::string_view::npos ? first : parse(part.substr(dash + 1));
    if (last < first) fail();
    for (int i = first; i <= last; ++i) indices.push_back(i);
  }
  return indices;
}

std::vector<double> ParseNonNegativeList(const Flags& flags, const std::string& flag, const std::string& text) {
  std::vector<double> values;
  if (text.empty() || text == "none") return values;
  for (std::string_view part : hpn::internal::SplitCommaList(text)) {
    double value = 0.0;
    const auto [ptr, error] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || error != std::errc() || ptr != part.data() + part.size() || !std::isfinite(value) || value < 0.0) {
      flags.Fail("--" + flag + " must be a comma-separated list of non-negative numbers, not '" + text + "'");
    }
    values.push_back(value);
  }
  return values;
}

std::vector<int> ParseWidths(const Flags& flags, const std::string& flag, const std::string& text) {
  return ParseIntList(flags, flag, text, 1);
}

std::vector<uint64_t> ParseSeeds(const Flags& flags, const std::string& flag, const std::string& text) {
  std::vector<uint64_t> seeds;
  for (std::string_view part : hpn::internal::SplitCommaList(text)) {
    uint64_t seed = 0;
    const auto [ptr, error] = std::from_chars(part.data(), part.data() + part.size(), seed);
    if (part.empty() || error != std::errc() || ptr != part.data() + part.size()) {
      flags.Fail("--" + flag + " must be a comma-separated list of non-negative integers, not '" + text + "'");
    }
    seeds.push_back(seed);
  }
  try {
    studies::CheckSeeds(seeds);
  } catch (const ArgumentError& e) {
    flags.Fail("--" + flag + " " + e.detail());
  }
  return seeds;
}

}  // namespace hpn::cli
