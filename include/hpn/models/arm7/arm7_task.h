// hpn/models/arm7/arm7_task.h: tasks of the arm7 world -- sequences of task-space waypoints.
//
// The task space is y = J z, a fixed linear map from the 7 joints to 4 task coordinates
// (a stand-in for forward kinematics, rad). Its 3-dimensional null space is where
// operators differ in posture: two operators can reach the same waypoint with different
// joint configurations. Each waypoint is J q for a joint posture q well inside the
// limits, so every waypoint is reachable.
#ifndef HPN_MODELS_ARM7_TASK_H_
#define HPN_MODELS_ARM7_TASK_H_

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hpn/models/arm7/arm7_dynamics.h"

namespace hpn::models {

inline constexpr int kArm7TaskDim = 4;

// J (4 x 7).
Eigen::MatrixXd Arm7TaskMap();

struct Arm7Task {
  std::string name;
  Eigen::VectorXd start_posture;          // 7 joints (rad)
  std::vector<Eigen::VectorXd> waypoints;  // each kArm7TaskDim (rad)

  // Mean of the waypoints: all a task-id-only (coarse) command can say.
  Eigen::VectorXd Centroid() const;
};

// Draws a task with `num_waypoints` waypoints from postures in the middle of the limits.
Arm7Task SampleArm7Task(const std::string& name, int num_waypoints,
                        const Arm7Dynamics::Parameters& physics, std::mt19937_64& rng);

}  // namespace hpn::models

#endif  // HPN_MODELS_ARM7_TASK_H_
