// hpn::JobRanks on MPI's world communicator (Boost.MPI over Open MPI), for hpn-mpi.
#ifndef HPN_TOOL_MPI_MPI_RANKS_H_
#define HPN_TOOL_MPI_MPI_RANKS_H_

#include <boost/mpi/communicator.hpp>

#include "hpn/job_ranks.h"

namespace hpn::mpi {

class MpiRanks final : public JobRanks {
 public:
  explicit MpiRanks(boost::mpi::communicator world) : world_(std::move(world)) {}
  int rank() const override { return world_.rank(); }
  int size() const override { return world_.size(); }
  std::vector<std::string> AllGather(const std::string& bytes) const override;
  void SumInPlace(std::span<double> values) const override;
  void SumInPlace(std::span<float> values) const override;
  void Broadcast(std::string* bytes) const override;

 private:
  boost::mpi::communicator world_;
};

}  // namespace hpn::mpi

#endif  // HPN_TOOL_MPI_MPI_RANKS_H_
