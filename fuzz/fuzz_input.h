// fuzz/fuzz_input.h: what every hpn fuzz target shares. hpn's readers take paths, so
// each input is written to a file of this process (reused, removed at exit), and the
// readers' contract is checked the same way everywhere: a bad file throws
// hpn::DatasetError naming that file in one line, and nothing else escapes.
#ifndef HPN_FUZZ_FUZZ_INPUT_H_
#define HPN_FUZZ_FUZZ_INPUT_H_

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "hpn/error.h"

namespace hpn::fuzz {

// $TMPDIR/hpn_fuzz_<pid>_<name>: one file per process and name, so parallel fuzzers
// (-jobs) do not share files; removed when the process exits normally.
inline const std::filesystem::path& ScratchPath(const std::string& name) {
  static std::map<std::string, std::filesystem::path> paths;  // nodes: references stay valid
  auto [it, added] = paths.try_emplace(name);
  if (added) {
    it->second = std::filesystem::temp_directory_path() /
                 ("hpn_fuzz_" + std::to_string(getpid()) + "_" + name);
    if (paths.size() == 1) {
      std::atexit([] {
        std::error_code ignored;
        for (const auto& [unused, path] : paths) std::filesystem::remove(path, ignored);
      });
    }
  }
  return it->second;
}

// Writes `size` bytes to ScratchPath(name) and returns the path.
inline const std::filesystem::path& WriteInput(const uint8_t* data, size_t size,
                                               const std::string& name) {
  const std::filesystem::path& path = ScratchPath(name);
  FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr || (size > 0 && std::fwrite(data, 1, size, file) != size) ||
      std::fclose(file) != 0) {
    std::perror(path.c_str());
    std::abort();  // the machine, not the input: stop rather than fuzz nothing
  }
  return path;
}

// Aborts (a finding) unless `e` is one line that names `path`.
inline void CheckError(const DatasetError& e, const std::filesystem::path& path) {
  const char* problem = std::strchr(e.what(), '\n') != nullptr ? "spans several lines"
                        : e.where().file != path.string()      ? "does not name the file"
                                                                : nullptr;
  if (problem != nullptr) {
    std::fprintf(stderr, "hpn fuzz: the error %s: %s\n", problem, e.what());
    std::abort();
  }
}

// Aborts (a finding) with `what` when `ok` is false.
inline void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "hpn fuzz: %s\n", what);
    std::abort();
  }
}

}  // namespace hpn::fuzz

#endif  // HPN_FUZZ_FUZZ_INPUT_H_
