#include "hpn/models/arm7/arm7_task.h"

#include "hpn/internal/check.h"
#include "hpn/rng.h"

namespace hpn::models {

Eigen::MatrixXd Arm7TaskMap() {
  // Rank 4: each task coordinate mixes a few joints, as a position or orientation of
  // the hand would; joints 4-6 share the last two rows, so they are redundant.
  Eigen::MatrixXd map(kArm7TaskDim, Arm7Dynamics::kStateDim);
  map << 0.8, 0.2, 0.3, 0.0, 0.1, 0.0, 0.0,
         0.0, 0.7, 0.0, 0.4, 0.0, 0.2, 0.0,
         0.0, 0.1, 0.5, 0.0, 0.5, 0.0, 0.3,
         0.0, 0.2, 0.0, -0.5, 0.0, 0.6, 0.2;
  return map;
}

Eigen::VectorXd Arm7Task::Centroid() const {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(kArm7TaskDim);
  for (const Eigen::VectorXd& w : waypoints) sum += w;
  return sum / static_cast<double>(std::max<size_t>(waypoints.size(), 1));
}

namespace {

// A posture in the middle `fraction` of every joint's range.
Eigen::VectorXd SamplePosture(const Arm7Dynamics::Parameters& physics, double fraction,
                              std::mt19937_64& rng) {
  Eigen::VectorXd q(Arm7Dynamics::kStateDim);
  for (int i = 0; i < Arm7Dynamics::kStateDim; ++i) {
    const double mid = 0.5 * (physics.lower[i] + physics.upper[i]);
    const double half = 0.5 * fraction * (physics.upper[i] - physics.lower[i]);
    q[i] = Uniform(rng, mid - half, mid + half);
  }
  return q;
}

}  // namespace

Arm7Task SampleArm7Task(const std::string& name, int num_waypoints,
                        const Arm7Dynamics::Parameters& physics, std::mt19937_64& rng) {
  internal::CheckPositive("SampleArm7Task", "num_waypoints", num_waypoints);
  const Eigen::MatrixXd map = Arm7TaskMap();
  Arm7Task task;
  task.name = name;
  task.start_posture = SamplePosture(physics, 0.4, rng);
  for (int i = 0; i < num_waypoints; ++i) {
    task.waypoints.push_back(map * SamplePosture(physics, 0.5, rng));
  }
  return task;
}

}  // namespace hpn::models
