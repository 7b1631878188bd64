#include "mpi_ranks.h"

#include <mpi.h>

#include <algorithm>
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

std::vector<std::string> MpiRanks::AllGather(const std::string& bytes) const {
  std::vector<std::string> all;
  boost::mpi::all_gather(world_, bytes, all);
  return all;
}

void MpiRanks::SumInPlace(std::span<double> values) const { SumOnEveryRank(world_, values, MPI_DOUBLE); }
void MpiRanks::SumInPlace(std::span<float> values) const { SumOnEveryRank(world_, values, MPI_FLOAT); }

void MpiRanks::Broadcast(std::string* bytes) const { boost::mpi::broadcast(world_, *bytes, 0); }

}  // namespace hpn::mpi
