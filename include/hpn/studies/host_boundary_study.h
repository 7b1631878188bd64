// hpn/studies/host_boundary_study.h: the host boundary on the stack world (docs/method.md
// §6): a host that consumes the dynamics is hurt when the dynamics are wrong; one that
// never reads them is not.
//
// Three controllers act on the stack world in closed loop, each built once with the
// trained kernel f and once with a scrambled f (its weights permuted, seeded):
//
//   clone     g by behaviour cloning on the demonstrations (regime clone): never reads f
//   freeze_g  g fitted through f (regime freeze)
//   planner   a one-step planner through f: the joint velocities minimising
//             |grip(f(z, a)) - u_target|^2 + w^2 |a|^2 (Ceres, numeric derivatives;
//             grip() is the arm's forward kinematics), the gripper as u says
//
// Read: stacked success and the tracking error (mean over the episodes' steps of
// |grip(z'_t) - u_t's target|, m: where the action brought the grip site against where
// the command asked) under each f, and tracking_ratio, scrambled / intact of the tracking
// error per seed (the report's mean is the mean of the per-seed ratios).
//
//   nlohmann::json r = RunHostBoundaryStudy(HostBoundaryStudyOptions{}, context);
#ifndef HPN_STUDIES_HOST_BOUNDARY_STUDY_H_
#define HPN_STUDIES_HOST_BOUNDARY_STUDY_H_

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/models/stack/stack_world.h"
#include "hpn/studies/stack_studies.h"

namespace hpn::studies {

struct HostBoundaryStudyOptions {
  StudyWorldOptions stack = StudyWorldOptions::Default("stack");  // the stack world: its physics plans
  std::vector<uint64_t> seeds = {0, 1, 2, 3};
  int demonstrations = 128;          // episodes
  int evaluation_episodes = 20;
  models::AdaptationOptions adaptation = StackClosedLoopStudyOptions::DefaultAdaptation();
  int adaptation_steps = 6000;
  double planner_action_weight = 0.05;  // w: keeps the under-determined solve near a = 0
  int planner_iterations = 10;       // Ceres iterations per control step

  void Validate() const;
  nlohmann::json ToJson() const;
};

// f with its network's weights permuted (seeded): a kernel of the same shape that no
// longer knows the physics.
models::DynamicsModel ScrambledDynamics(const models::DynamicsModel& f, uint64_t seed);

// The one-step planner through f as a controller (see the header comment); f and world
// must outlive it.
models::StackController OneStepPlanner(const models::DynamicsModel& f, const models::StackWorld& world,
                                       double action_weight, int iterations);

// kind "host_boundary": controllers.<name>.{intact, scrambled}.{success_rate,
// tracking_error} and controllers.<name>.tracking_ratio (scrambled / intact), with std.
nlohmann::json RunHostBoundaryStudy(const HostBoundaryStudyOptions& options, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_HOST_BOUNDARY_STUDY_H_
