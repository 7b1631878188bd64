// hpn-mpi: the hpn tool on MPI ranks (mpiexec -n R hpn-mpi <command> ...).
//
// Every rank runs the same command. Reverse scoring splits its trial chunks over the
// ranks and training its minibatches (hpn/job_ranks.h); rank 0 alone prints and writes.
// Each rank runs one thread unless --threads or HPN_NUM_THREADS says otherwise. A rank
// that fails prints one line naming itself and aborts the whole job, so no rank is left
// waiting in a collective.
#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <boost/mpi/environment.hpp>
#include <csignal>
#include <cstdlib>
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

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGXFSZ, SIG_IGN);  // as hpn's main: a file-size limit fails the write
  hpn::RemoveTemporaryFilesOnSignals();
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
  // A bad command line (exit 2) is the same on every rank: rank 0 says it once. Any other
  // failure may be one rank's own (its input, its share): that rank says it.
  if (!error.empty() && (code != 2 || ranks.rank() == 0)) {
    [[maybe_unused]] const ssize_t written = ::write(error_fd, error.data(), error.size());
  }
  if (code != 0 && ranks.size() > 1) {
    // The other ranks may be inside a collective: end them all, with this exit code.
    MPI_Abort(world, code);
  }
  return code;
}
