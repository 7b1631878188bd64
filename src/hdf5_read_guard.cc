#include "hdf5_read_guard.h"

#include <fcntl.h>
#include <hdf5.h>
#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "hdf5_support.h"  // kMaxExpansion
#include "hpn/internal/check.h"

// A sanitizer's death callback is the fuzzer's: run in the child, it would save the
// input as a crash of the caller's (weak: absent outside sanitizer builds).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace hpn::hdf5 {

namespace {

constexpr const char* kSecondsVariable = "HPN_HDF5_CHECK_SECONDS";
constexpr double kDefaultSeconds = 10.0;
constexpr double kBytesPerSecond = 16.0 * (1 << 20);  // the slowest read a good file is allowed
constexpr int64_t kMemoryMargin = int64_t{256} << 20;  // libhdf5's caches, the allocator's slack

// What the child last noted, in memory it shares with the caller (set up once, before
// the first fork), read by the caller after the child is gone.
struct Note {
  char field[1024];
  int64_t episode;
  bool has_episode;
  bool set;
};

Note* shared_note = nullptr;  // the caller's view
Note* child_note = nullptr;   // set in a child only: NoteReading writes here
bool in_child = false;

Note* SharedNote() {
  if (shared_note == nullptr) {
    void* memory = ::mmap(nullptr, sizeof(Note), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (memory != MAP_FAILED) shared_note = static_cast<Note*>(memory);
  }
  return shared_note;  // null if the map failed: messages then name the caller's object
}

// ---- the answer on the pipe: 'R' (returned), 'M' (out of memory), 'X' (another exception) or 'D' and the
// DatasetError's kind, location and message, each string length-prefixed.

void PutNumber(std::string& out, int64_t value) { out.append(reinterpret_cast<const char*>(&value), sizeof(value)); }
void PutString(std::string& out, const std::string& value) {
  PutNumber(out, static_cast<int64_t>(value.size()));
  out += value;
}

std::string Encode(const DatasetError& e) {
  std::string out = "D";
  PutNumber(out, static_cast<int64_t>(e.kind()));
  PutString(out, e.where().file);
  PutString(out, e.where().field);
  PutNumber(out, e.where().episode.has_value());
  PutNumber(out, e.where().episode.value_or(0));
  PutNumber(out, e.where().row.has_value());
  PutNumber(out, e.where().row.value_or(0));
  PutString(out, e.what());
  return out;
}

class Decoder {
 public:
  explicit Decoder(std::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  int64_t Number() {
    int64_t value = 0;
    if (in_.size() < sizeof(value)) return Fail();
    std::memcpy(&value, in_.data(), sizeof(value));
    in_.remove_prefix(sizeof(value));
    return value;
  }
  std::string String() {
    const int64_t size = Number();
    if (!ok_ || size < 0 || static_cast<uint64_t>(size) > in_.size()) {
      Fail();
      return "";
    }
    std::string value(in_.substr(0, static_cast<size_t>(size)));
    in_.remove_prefix(static_cast<size_t>(size));
    return value;
  }

 private:
  int64_t Fail() {
    ok_ = false;
    return 0;
  }
  std::string_view in_;
  bool ok_ = true;
};

std::optional<DatasetError> Decode(std::string_view answer) {
  Decoder in(answer.substr(1));
  const int64_t kind = in.Number();
  FileLocation where;
  where.file = in.String();
  where.field = in.String();
  const bool has_episode = in.Number() != 0;
  const int64_t episode = in.Number();
  const bool has_row = in.Number() != 0;
  const int64_t row = in.Number();
  const std::string message = in.String();
  if (!in.ok() || kind < 0 || kind > static_cast<int64_t>(DatasetErrorKind::kUnknownId)) return std::nullopt;
  if (has_episode) where.episode = episode;
  if (has_row) where.row = row;
  return DatasetError::FromParts(static_cast<DatasetErrorKind>(kind), std::move(where), message);
}

// ---- the child --------------------------------------------------------------------

// The caller's address space now, in bytes (nothing if /proc cannot say).
std::optional<int64_t> AddressSpaceBytes() {
  std::ifstream statm("/proc/self/statm");
  int64_t pages = 0;
  if (!(statm >> pages)) return std::nullopt;
  return pages * static_cast<int64_t>(::sysconf(_SC_PAGESIZE));
}

// Everything of the caller's that must not act in the child, undone; then the limits.
// Signals stay blocked (CheckInChild blocked them) until the handlers are reset and the
// limits set; then the caller's own mask returns (a signal it blocks stays blocked).
void PrepareChild(pid_t caller, std::optional<int64_t> memory_limit, const sigset_t& caller_mask) {
  for (int signal_number = 1; signal_number < NSIG; ++signal_number) {
    struct sigaction action {};
    if (::sigaction(signal_number, nullptr, &action) != 0) continue;  // SIGKILL, SIGSTOP, RT signals in use
    if (action.sa_handler == SIG_DFL || action.sa_handler == SIG_IGN) continue;
    action = {};
    action.sa_handler = SIG_DFL;
    ::sigaction(signal_number, &action, nullptr);
  }
  if (__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback(nullptr);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != caller) ::_exit(1);  // the caller died before the line above
  const struct rlimit no_core {0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  if (memory_limit) {
    const auto bytes = static_cast<rlim_t>(*memory_limit);
    const struct rlimit limit {bytes, bytes};
    ::setrlimit(RLIMIT_AS, &limit);
  }
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    if (null > STDERR_FILENO) ::close(null);
  }
  ::pthread_sigmask(SIG_SETMASK, &caller_mask, nullptr);
}

bool WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

[[noreturn]] void RunChild(int answer_fd, pid_t caller, std::optional<int64_t> memory_limit,
                           const sigset_t& caller_mask, const std::function<void()>& read) {
  in_child = true;
  child_note = shared_note;
  PrepareChild(caller, memory_limit, caller_mask);
  std::string answer;
  try {
    read();
    // A heap libhdf5 overran without crashing would crash the caller later: free what
    // libhdf5 holds on its free lists and walk the allocator's, so that glibc's checks
    // meet such damage here, in the child.
    H5garbage_collect();
    ::malloc_trim(0);
    answer = "R";
  } catch (const DatasetError& e) {
    answer = Encode(e);
  } catch (const std::bad_alloc&) {
    // Past the memory limit: the caller must not repeat the read without it. With no limit
    // (the caller's size unknown) the machine is short of memory: the caller's read says so.
    answer = memory_limit ? "M" : "X";
  } catch (const std::length_error&) {
    answer = memory_limit ? "M" : "X";
  } catch (...) {
    answer = "X";
  }
  ::_exit(WriteAll(answer_fd, answer) ? 0 : 1);
}

// ---- the caller -------------------------------------------------------------------

struct Outcome {
  std::string answer;
  int status = 0;
  bool timed_out = false;
};

// Reads the child's answer until it closes the pipe (it ends) or `seconds` pass, then
// reaps it: always, so no zombie is left; SIGKILL first when out of time.
Outcome Await(pid_t child, int answer_fd, double seconds) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  const auto remaining_ms = [&] {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    return static_cast<int>(std::clamp<int64_t>(left, 0, 1 << 30));
  };
  Outcome outcome;
  bool open = true;
  while (open) {
    if (remaining_ms() == 0) {
      outcome.timed_out = true;
      break;
    }
    struct pollfd p {answer_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, remaining_ms());
    if (ready <= 0) continue;  // out of time (checked above) or EINTR
    char buffer[4096];
    const ssize_t n = ::read(answer_fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) open = false;  // end of the answer: the child is exiting
    else outcome.answer.append(buffer, static_cast<size_t>(n));
  }
  // The pipe closes only as the child exits; still, never wait past the deadline.
  while (!outcome.timed_out) {
    const pid_t done = ::waitpid(child, &outcome.status, WNOHANG);
    if (done == child) return outcome;
    if (done < 0 && errno != EINTR) return outcome;
    if (remaining_ms() == 0) outcome.timed_out = true;
    else ::usleep(200);
  }
  ::kill(child, SIGKILL);
  while (::waitpid(child, &outcome.status, 0) < 0 && errno == EINTR) {
  }
  return outcome;
}

// The signals a fault in the reading code ends a process with.
bool IsCrash(int signal_number) {
  for (const int crash : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGTRAP, SIGSYS}) {
    if (signal_number == crash) return true;
  }
  return false;
}

std::string SignalName(int signal_number) {
  const char* abbreviation = ::sigabbrev_np(signal_number);
  return abbreviation != nullptr ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal_number);
}

std::string FormatSeconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", seconds);
  return text;
}

// Where the child was: the object it noted last, else the caller's.
FileLocation Where(const FileLocation& caller) {
  if (shared_note == nullptr || !shared_note->set) return caller;
  FileLocation where = caller;
  where.field = shared_note->field;
  where.episode = shared_note->has_episode ? std::optional<int64_t>(shared_note->episode) : std::nullopt;
  where.row.reset();
  return where;
}

constexpr const char* kDamagedHint = "the file is damaged: write it again, or check the copy";

}  // namespace

Hdf5Lock::Hdf5Lock() {
  static std::recursive_mutex mutex;
  if (!in_child) lock_ = std::unique_lock(mutex);
}

std::optional<double> CheckSeconds(int64_t file_size) {
  double base = kDefaultSeconds;
  if (const char* text = std::getenv(kSecondsVariable); text != nullptr && *text != '\0') {
    const std::string_view value(text);
    const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), base);
    if (error != std::errc() || end != value.data() + value.size() || !(base >= 0.0) || base > 1e6) {
      internal::ThrowInvalidArgument("CheckSeconds", kSecondsVariable,
                                     "is '" + std::string(value) +
                                         "', but must be a number of seconds from 0 (no check) to 1e6.");
    }
  }
  if (base == 0.0) return std::nullopt;
  return base + static_cast<double>(file_size) / kBytesPerSecond;
}

void CheckInChild(const FileLocation& where, int64_t file_size, const std::function<void()>& read) {
  if (in_child) return;
  const std::optional<double> seconds = CheckSeconds(file_size);
  if (!seconds) return;
  const Hdf5Lock lock;
  Note* note = SharedNote();
  if (note != nullptr) *note = Note{};
  std::optional<int64_t> memory_limit = AddressSpaceBytes();
  if (memory_limit) *memory_limit += 2 * (kMaxExpansion * file_size + (int64_t{1} << 20)) + kMemoryMargin;
  int pipe_fds[2];
  // Close-on-exec: a child another thread starts with exec must not hold the pipe open.
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    throw DatasetError(DatasetErrorKind::kIo, where,
                       std::string("cannot check the HDF5 file in a separate process: pipe: ") + std::strerror(errno),
                       std::string("set ") + kSecondsVariable + "=0 to read it unchecked");
  }
  // Signals wait until the child has reset its handlers: none may run the caller's there.
  sigset_t all, before;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &before);
  const pid_t caller = ::getpid();
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_fds[0]);
    RunChild(pipe_fds[1], caller, memory_limit, before, read);
  }
  const int fork_error = errno;
  ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
  ::close(pipe_fds[1]);
  if (child < 0) {
    ::close(pipe_fds[0]);
    throw DatasetError(DatasetErrorKind::kIo, where,
                       std::string("cannot check the HDF5 file in a separate process: fork: ") +
                           std::strerror(fork_error),
                       std::string("free memory or processes, or set ") + kSecondsVariable + "=0 to read it unchecked");
  }
  const Outcome outcome = Await(child, pipe_fds[0], *seconds);
  ::close(pipe_fds[0]);

  if (outcome.timed_out) {
    throw DatasetError(DatasetErrorKind::kCorrupted, Where(where),
                       "corrupted HDF5 file: libhdf5 did not finish reading it within " + FormatSeconds(*seconds) + " s",
                       std::string("if the file is good and only slow to read, raise ") + kSecondsVariable +
                           " (default 10, plus 1 s per 16 MiB of file)");
  }
  if (WIFSIGNALED(outcome.status)) {
    const int signal_number = WTERMSIG(outcome.status);
    const std::string name = SignalName(signal_number);
    if (IsCrash(signal_number)) {
      throw DatasetError(DatasetErrorKind::kCorrupted, Where(where),
                         "corrupted HDF5 file: libhdf5 crashed reading it (" + name + ")", kDamagedHint);
    }
    // Not the file's doing: a Ctrl-C to the process group, the out-of-memory killer.
    throw DatasetError(DatasetErrorKind::kIo, where,
                       "checking the HDF5 file in a separate process was interrupted (" + name + ")",
                       signal_number == SIGKILL ? "the system may be out of memory: free some, or read it again"
                                                : "read it again");
  }
  const bool answered = WIFEXITED(outcome.status) && WEXITSTATUS(outcome.status) == 0 && !outcome.answer.empty();
  if (answered && outcome.answer == "M") {
    throw DatasetError(DatasetErrorKind::kCorrupted, Where(where),
                       "corrupted HDF5 file: reading it needs more memory than a file of " + std::to_string(file_size) +
                           " bytes can hold",
                       kDamagedHint);
  }
  if (answered && outcome.answer[0] == 'D') {
    if (std::optional<DatasetError> error = Decode(outcome.answer)) throw *error;
  } else if (answered && (outcome.answer == "R" || outcome.answer == "X")) {
    return;  // the caller's read is now safe to make
  }
  // A sanitizer's report in the child ends it with exit status 1.
  throw DatasetError(DatasetErrorKind::kCorrupted, Where(where),
                     "corrupted HDF5 file: reading it ended abnormally (exit status " +
                         std::to_string(WEXITSTATUS(outcome.status)) + ")",
                     kDamagedHint);
}

void NoteReading(const FileLocation& where) {
  if (child_note == nullptr) return;
  const size_t size = std::min(where.field.size(), sizeof(child_note->field) - 1);
  std::memcpy(child_note->field, where.field.data(), size);
  child_note->field[size] = '\0';
  child_note->has_episode = where.episode.has_value();
  child_note->episode = where.episode.value_or(0);
  child_note->set = true;
}

}  // namespace hpn::hdf5
