// A command's flags, on Boost.Program_options, with hpn's conventions:
//   * every flag is bound to a variable; its default is the variable's value, printed in
//     --help as a person would type it (0.1, not 0.10000000000000001);
//   * no prefix guessing: --dyn is not --dynamics;
//   * unsigned values (seeds) refuse a minus sign instead of wrapping around;
//   * a library check that refuses a flag's value is reported against the flag as the
//     user typed it (Check), and so is a file of the wrong kind (Load);
//   * every such problem is a UsageError: one line, exit code 2.
//
//   Flags flags("train dynamics", "--data D --seed S --out F [options]");
//   flags.Required("data", &data_path, "dataset (.h5 or .csv)")
//        .Add("validation", &options.validation_fraction, "held-out fraction", "validation_fraction");
//   if (!flags.Parse(args)) return 0;                         // --help was shown
//   flags.Check([&] { options.Validate(); });                 // --validation is 0.95, but must be ...
#ifndef HPN_TOOL_FLAGS_H_
#define HPN_TOOL_FLAGS_H_

#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <boost/program_options.hpp>

#include "commands.h"
#include "hpn/argument_error.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "hpn/internal/strict_json.h"
#include "hpn/threads.h"

namespace hpn::cli {

namespace po = boost::program_options;

class Flags {
 public:
  Flags(std::string command, std::string synopsis);

  const std::string& command() const { return command_; }

  // --name VALUE into *target, defaulting to its current value. `field` is the library's
  // name for the same value when it differs from the flag's ("validation_fraction").
  template <typename T>
  Flags& Add(const std::string& name, T* target, const std::string& help, const std::string& field = "") {
    Map(name, field);
    if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
      AddUnsigned(name, target, help, false);
    } else {
      options_.add_options()(name.c_str(), po::value<T>(target)->default_value(*target, Text(*target)), help.c_str());
    }
    return *this;
  }
  // --name VALUE that must be given.
  template <typename T>
  Flags& Required(const std::string& name, T* target, const std::string& help, const std::string& field = "") {
    Map(name, field);
    if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
      AddUnsigned(name, target, help, true);
    } else {
      options_.add_options()(name.c_str(), po::value<T>(target)->required(), help.c_str());
    }
    return *this;
  }
  // --name VALUE with no default; Given(name) says whether it was.
  template <typename T>
  Flags& Optional(const std::string& name, T* target, const std::string& help, const std::string& field = "") {
    Map(name, field);
    if constexpr (std::is_unsigned_v<T> && !std::is_same_v<T, bool>) {
      AddUnsigned(name, target, help, false, /*optional=*/true);
    } else {
      options_.add_options()(name.c_str(), po::value<T>(target), help.c_str());
    }
    return *this;
  }
  // A flag without a value ("quiet,q" for --quiet and -q).
  Flags& Switch(const std::string& names, const std::string& help);
  // The next positional argument fills --name.
  Flags& Positional(const std::string& name);

  // Parses args. Returns false after printing --help; throws UsageError for anything
  // the command line gets wrong.
  bool Parse(const Args& args);
  bool Given(const std::string& name) const { return values_.count(name) > 0; }
  bool Defaulted(const std::string& name) const { return values_.count(name) && values_[name].defaulted(); }

  // Throws UsageError{command, message}.
  [[noreturn]] void Fail(const std::string& message) const;
  // Runs check(); a library's ArgumentError or DomainError/InvalidArgument about one of
  // this command's values becomes a UsageError naming the flag ("--lr is -1, but must
  // be positive."), any other argument error a UsageError with the library's message.
  template <typename F>
  auto Check(F&& check) const -> decltype(check()) {
    try {
      return check();
    } catch (const ArgumentError& e) {
      FailOn(e);
    }
  }
  // Runs check(); any argument error in it is about --flag ("--source is 'x', but ...").
  template <typename F>
  auto CheckFlag(const std::string& flag, F&& check) const -> decltype(check()) {
    try {
      return check();
    } catch (const ArgumentError& e) {
      Fail("--" + flag + " " + e.detail());
    }
  }
  // Runs load() for the file given to --flag; a file of another kind (a dataset given as
  // a model, a dynamics model given as habits) becomes a UsageError naming the flag. A
  // JSON library error a loader let through becomes a DatasetError naming the file.
  template <typename F>
  auto Load(const std::string& flag, F&& load) const -> decltype(load()) {
    try {
      return load();
    } catch (const DatasetError& e) {
      if (e.kind() != DatasetErrorKind::kWrongFormat) throw;
      Fail("--" + flag + ": " + e.what());
    } catch (const nlohmann::json::exception& e) {
      throw DatasetError(DatasetErrorKind::kCorrupted, {ValueOf(flag)}, internal::JsonLibraryMessage(e),
                         "write the file again with the command that made it");
    }
  }
  // The value given to --name, as typed ("" when it was not given or is not text).
  std::string ValueOf(const std::string& name) const;
  // Refuses an output path that is not a file (a directory, device, FIFO), and one that
  // names the same file as any other flag's value (an input the command reads, or
  // another output; symlinks and hard links followed), before any work.
  void CheckOutput(const std::string& flag, const std::string& path) const;

  // Where the human summary goes: stdout, or stderr when --out is standard output.
  static std::FILE* SummaryStream(const std::string& out);

 private:
  template <typename T>
  static std::string Text(const T& value) {
    if constexpr (std::is_same_v<T, std::string>) {
      return value;
    } else if constexpr (std::is_same_v<T, bool>) {
      return value ? "true" : "false";
    } else {
      return hpn::internal::FormatValue(value);
    }
  }
  template <typename T>
  void AddUnsigned(const std::string& name, T* target, const std::string& help, bool required, bool optional = false) {
    auto* text = new std::string(optional ? "" : Text(*target));
    texts_.emplace_back(text);
    auto value = po::value<std::string>(text);
    if (required) value->required();
    else if (!optional) value->default_value(*text);
    options_.add_options()(name.c_str(), value, help.c_str());
    conversions_.push_back([this, name, target, text] {
      if (Given(name) || !text->empty()) *target = static_cast<T>(ParseUnsigned(name, *text));
    });
  }
  uint64_t ParseUnsigned(const std::string& name, const std::string& text) const;
  void Map(const std::string& name, const std::string& field);
  [[noreturn]] void FailOn(const ArgumentError& e) const;

  std::string command_, synopsis_;
  po::options_description options_{"options"};
  po::positional_options_description positional_;
  po::variables_map values_;
  // --threads (every command has it), else HPN_NUM_THREADS, else all cores: held while
  // the command runs.
  int threads_ = 0;
  std::unique_ptr<ThreadLimit> thread_limit_;
  std::map<std::string, std::string> flag_of_field_;  // the library's name -> the flag
  std::vector<std::function<void()>> conversions_;
  std::vector<std::unique_ptr<std::string>> texts_;
};

// "3,0,5" -> {3, 0, 5}; "" or "none" -> {}. UsageError naming --flag for a value that is
// not an integer or is below min_value.
std::vector<int> ParseIntList(const Flags& flags, const std::string& flag, const std::string& text, int min_value);
// "0-3,7" -> {0, 1, 2, 3, 7}: indices and inclusive ranges, each in [0, count); "" or
// "all" -> every index. UsageError naming --flag otherwise.
std::vector<int> ParseIndexRanges(const Flags& flags, const std::string& flag, const std::string& text, int count);
// "0,0.1,1" -> {0, 0.1, 1}; "" or "none" -> {}. UsageError naming --flag for a value that
// is not a finite number or is negative.
std::vector<double> ParseNonNegativeList(const Flags& flags, const std::string& flag, const std::string& text);
// "256,256" -> {256, 256}; "" or "none" -> {} (no hidden layer).
std::vector<int> ParseWidths(const Flags& flags, const std::string& flag, const std::string& text);
// "0,1,2" -> {0, 1, 2}: distinct non-negative integers, at least one.
std::vector<uint64_t> ParseSeeds(const Flags& flags, const std::string& flag, const std::string& text);

// --seeds LIST (mean and std over them) or --seed S (that one alone), not both.
struct SeedsFlags {
  std::string seeds_text;
  uint64_t seed = 0;

  explicit SeedsFlags(std::string default_seeds) : seeds_text(std::move(default_seeds)) {}
  void Add(Flags& flags, const std::string& what = "") {
    flags.Add("seeds", &seeds_text, "comma list of distinct seeds" + what + ": mean and std")
        .Optional("seed", &seed, "one seed alone (instead of --seeds)");
  }
  std::vector<uint64_t> Seeds(const Flags& flags) const {
    if (!flags.Given("seed")) return ParseSeeds(flags, "seeds", seeds_text);
    if (!flags.Defaulted("seeds")) flags.Fail("give --seed or --seeds, not both");
    return {seed};
  }
};

}  // namespace hpn::cli

#endif  // HPN_TOOL_FLAGS_H_
