// Generates a small arm7 dataset through the world registry, writes it, reads it back
// and scores a posterior: calls into hpn's libraries, through the installed headers.
#include <cstdio>
#include <filesystem>

#include "hpn/dataset_io.h"
#include "hpn/inference/posterior.h"
#include "hpn/version.h"
#include "hpn/worlds/world_registry.h"

int main() {
  const hpn::Dataset d = hpn::worlds::MakeWorld("arm7", {{"num_operators", 2},
                                                        {"num_tasks", 1},
                                                        {"episodes_per_operator_task", 1},
                                                        {"steps_per_episode", 10},
                                                        {"waypoints_per_task", 2}})
                             ->Generate(1);
  const auto path = std::filesystem::temp_directory_path() / "hpn_consumer.h5";
  hpn::WriteDataset(d, path);
  const hpn::Dataset back = hpn::ReadDataset(path);
  std::filesystem::remove(path);
  Eigen::VectorXd log_joint(2);
  log_joint << 0.0, 1.0;
  const auto posterior = hpn::inference::Posterior::FromLogJoint(log_joint);
  std::printf("hpn %s: %lld transitions, posterior argmax %d\n", HPN_VERSION_STRING,
              static_cast<long long>(back.num_transitions()), posterior.Argmax());
  return back.num_transitions() == 20 && posterior.Argmax() == 1 ? 0 : 1;
}
