#include "mpi_ranks.h"

#include <mpi.h>

#include <boost/mpi/collectives.hpp>
#include <limits>
#include <stdexcept>

namespace hpn::mpi {
namespace {

// MPI counts are ints: a longer span goes in int-sized pieces.
template <typename T>
void AllreduceSum(const boost::mpi::communicator& world, std::span<T> values, MPI_Datatype type) {
  constexpr size_t kPiece = std::numeric_limits<int>::max() / 2;
  for (size_t first = 0; first < values.size(); first += kPiece) {
    const int count = static_cast<int>(std::min(kPiece, values.size() - first));
    if (MPI_Allreduce(MPI_IN_PLACE, values.data() + first, count, type, MPI_SUM, world) != MPI_SUCCESS) {
      throw std::runtime_error("MPI_Allreduce failed");
    }
  }
}

}  // namespace

std::vector<std::string> MpiRanks::AllGather(const std::string& bytes) const {
  std::vector<std::string> all;
  boost::mpi::all_gather(world_, bytes, all);
  return all;
}

void MpiRanks::SumInPlace(std::span<double> values) const { AllreduceSum(world_, values, MPI_DOUBLE); }
void MpiRanks::SumInPlace(std::span<float> values) const { AllreduceSum(world_, values, MPI_FLOAT); }

void MpiRanks::Broadcast(std::string* bytes) const { boost::mpi::broadcast(world_, *bytes, 0); }

}  // namespace hpn::mpi
