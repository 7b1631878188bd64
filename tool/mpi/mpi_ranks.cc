#include "mpi_ranks.h"

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <boost/mpi/collectives.hpp>
#include <limits>
#include <stdexcept>

namespace hpn::mpi {
namespace {

// The sum reduced onto rank 0, then broadcast: MPI_Allreduce need not hand every rank
// the same bits, and data-parallel training needs them, or the ranks' parameters would
// drift apart. MPI counts are ints: a longer span goes in int-sized pieces.
template <typename T>
void SumOnEveryRank(const boost::mpi::communicator& world, std::span<T> values, MPI_Datatype type) {
  constexpr size_t kPiece = std::numeric_limits<int>::max() / 2;
  for (size_t first = 0; first < values.size(); first += kPiece) {
    const int count = static_cast<int>(std::min(kPiece, values.size() - first));
    T* data = values.data() + first;
    const bool root = world.rank() == 0;
    if (MPI_Reduce(root ? MPI_IN_PLACE : data, data, count, type, MPI_SUM, 0, world) != MPI_SUCCESS ||
        MPI_Bcast(data, count, type, 0, world) != MPI_SUCCESS) {
      throw std::runtime_error("MPI_Reduce / MPI_Bcast of a sum failed");
    }
  }
}

}  // namespace

MpiRanks::MpiRanks(const boost::mpi::communicator& world)
    : world_(world), agreements_(world, boost::mpi::comm_duplicate) {}

std::optional<int> MpiRanks::Agree(int mine, int patience_ms) const {
  // Non-blocking on every rank: MPI never matches a blocking collective with a
  // non-blocking one, and a failing rank must be able to give up waiting.
  if (agreement_request_ != MPI_REQUEST_NULL) return std::nullopt;  // an earlier one never completed
  agreement_mine_ = mine;
  agreement_lowest_ = mine;
  if (MPI_Iallreduce(&agreement_mine_, &agreement_lowest_, 1, MPI_INT, MPI_MIN, agreements_, &agreement_request_) !=
      MPI_SUCCESS) {
    throw std::runtime_error("MPI_Iallreduce of the failure agreement failed");
  }
  if (patience_ms < 0) {
    MPI_Wait(&agreement_request_, MPI_STATUS_IGNORE);
    return agreement_lowest_;
  }
  int done = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(patience_ms);
  while (true) {
    MPI_Test(&agreement_request_, &done, MPI_STATUS_IGNORE);  // sets the request to null when done
    if (done || std::chrono::steady_clock::now() >= deadline) break;
    ::usleep(1000);
  }
  if (!done) return std::nullopt;
  return agreement_lowest_;
}

void MpiRanks::ThrowIfAnotherRankFailed() const {
  const int lowest = *Agree(size(), -1);
  if (lowest < size()) {
    lowest_failed_ = lowest;
    throw AnotherRankFailed(lowest);
  }
}

std::optional<int> MpiRanks::AgreeOnFailures(bool failed, int patience_ms) const {
  if (lowest_failed_) return lowest_failed_;  // this rank's command ended in the agreement
  return Agree(failed ? rank() : size(), failed ? patience_ms : -1);
}

std::vector<std::string> MpiRanks::AllGather(const std::string& bytes) const {
  ThrowIfAnotherRankFailed();
  std::vector<std::string> all;
  boost::mpi::all_gather(world_, bytes, all);
  return all;
}

void MpiRanks::SumInPlace(std::span<double> values) const {
  ThrowIfAnotherRankFailed();
  SumOnEveryRank(world_, values, MPI_DOUBLE);
}

void MpiRanks::SumInPlace(std::span<float> values) const {
  ThrowIfAnotherRankFailed();
  SumOnEveryRank(world_, values, MPI_FLOAT);
}

void MpiRanks::Broadcast(std::string* bytes) const {
  ThrowIfAnotherRankFailed();
  boost::mpi::broadcast(world_, *bytes, 0);
}

}  // namespace hpn::mpi
