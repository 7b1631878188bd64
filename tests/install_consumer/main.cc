// Generates a small arm7 dataset, writes it, reads it back and scores a posterior:
// one call into each of hpn's three libraries, through the installed headers.
#include <cstdio>
#include <filesystem>

#include "hpn/dataset_io.h"
#include "hpn/inference/posterior.h"
#include "hpn/models/arm7_world.h"
#include "hpn/version.h"

int main() {
  hpn::models::Arm7Options options;
  options.num_operators = 2;
  options.num_tasks = 1;
  options.episodes_per_operator_task = 1;
  options.steps_per_episode = 10;
  options.waypoints_per_task = 2;
  const hpn::Dataset d = hpn::models::GenerateArm7(options, 1);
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
