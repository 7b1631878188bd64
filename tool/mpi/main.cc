// hpn-mpi: the hpn tool on MPI ranks (mpiexec -n R hpn-mpi <command> ...).
//
// Every rank runs the same command. Reverse scoring splits its trial chunks over the
// ranks and training its minibatches (hpn/job_ranks.h); rank 0 alone prints and writes.
// Each rank runs one thread unless --threads or HPN_NUM_THREADS says otherwise.
//
// A failure ends the job with one line and a non-zero exit code. When every rank fails
// (a bad command line, a missing input) rank 0 says why; when one rank fails alone (its
// shard, its share) that rank says it, naming itself. The job is then aborted, so no
// rank is left waiting in a collective, without Open MPI's banner about the abort.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <boost/mpi/environment.hpp>
#include <csignal>
#include <cstdlib>
#include <optional>
#include <string>

#include "hpn/temporary_files.h"
#include "mpi_ranks.h"
#include "tool_main.h"

namespace {

// Rank 0's standard output and error stay the job's; the other ranks' go to /dev/null,
// except the error line, which goes to the stderr they started with.
int QuietenUnlessRoot(int rank) {
  const int error_fd = ::dup(STDERR_FILENO);
  if (rank != 0) {
    const int null_fd = ::open("/dev/null", O_WRONLY);
    if (null_fd >= 0) {
      ::dup2(null_fd, STDOUT_FILENO);
      ::dup2(null_fd, STDERR_FILENO);
      ::close(null_fd);
    }
  }
  return error_fd;
}

// A failing rank waits this long for the others to agree (at their next collective or
// their end) before it reports for itself.
constexpr int kPatienceMs = 2000;

// Another rank reports and aborts the job, which ends this one; should it not, this
// rank ends the job itself.
[[noreturn]] void AwaitTheAbort(const boost::mpi::communicator& world, int code) {
  for (int waited = 0; waited < 30; ++waited) ::sleep(1);
  MPI_Abort(world, code);
  std::_Exit(code);
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // as hpn's main: a file-size limit fails the write
  hpn::RemoveTemporaryFilesOnSignals();
  // Open MPI's help messages off (unless the user sets this): the abort below would print
  // a banner of 8-11 lines after the one line that says what failed.
  ::setenv("OMPI_MCA_orte_execute_quiet", "1", /*overwrite=*/0);
  // hpn calls MPI from the main thread only (its parallel loops never do).
  boost::mpi::environment environment(argc, argv, boost::mpi::threading::funneled);
  const boost::mpi::communicator world;
  const hpn::mpi::MpiRanks ranks(world);
  const hpn::ScopedJobRanks installed(ranks);
  ::setenv("HPN_NUM_THREADS", "1", /*overwrite=*/0);
  const int error_fd = QuietenUnlessRoot(ranks.rank());

  hpn::cli::ToolIdentity identity;
  identity.name = "hpn-mpi";
  identity.where = " (rank " + std::to_string(ranks.rank()) + " of " + std::to_string(ranks.size()) + ")";
  std::string error;
  identity.report_error = [&error](const std::string& line) { error += line; };
  const int code = hpn::cli::ToolMain(argc, argv, identity);
  const std::optional<int> lowest_failed = ranks.AgreeOnFailures(code != 0, kPatienceMs);
  if (lowest_failed == ranks.size()) return code;  // no rank failed: 0
  if (lowest_failed && *lowest_failed != ranks.rank()) AwaitTheAbort(world, code != 0 ? code : 1);
  // The lowest failing rank, or a failing rank the others did not answer: it reports.
  [[maybe_unused]] const ssize_t written = ::write(error_fd, error.data(), error.size());
  // The other ranks may be inside a collective: end them all, with this exit code. (A
  // non-zero return after MPI_Finalize would make mpiexec print its own banner.)
  MPI_Abort(world, code);
  return code;
}
