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
#ifndef HPN_STUDIES_HOST_BOUNDARY_STUDY_H_
#define HPN_STUDIES_HOST_BOUNDARY_STUDY_H_

#include <array>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hpn/models/dynamics/dynamics_model.h"
#include "hpn/internal/json_fields.h"
#include "hpn/models/stack/stack_world.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/studies/stack_studies.h"

namespace hpn::studies {

struct HostBoundaryStudyOptions : ClosedLoopAdaptationOptions {
  double planner_action_weight = 0.05;  // w: keeps the under-determined solve near a = 0
  int planner_iterations = 10;       // Ceres iterations per control step

  HostBoundaryStudyOptions() { evaluation_episodes = 20; }  // per controller and seed
  // The world must be stack (the planner plans through its kinematics), with targets in u.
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

// One controller's closed-loop episodes under one f.
struct HostCell {
  double success_rate = 0.0;    // stacked, over the evaluation episodes
  double tracking_error = 0.0;  // m, the mean over episodes

  HPN_JSON_FIELDS(HostCell, success_rate, tracking_error)
};

// One controller under the trained and the scrambled f.
struct HostController {
  HostCell intact;
  HostCell scrambled;
  double tracking_ratio = 0.0;  // scrambled / intact tracking error

  HPN_JSON_FIELDS(HostController, intact, scrambled, tracking_ratio)
};

// One pipeline seed: the three controllers.
struct HostBoundaryRun {
  HostController clone;
  HostController freeze_g;
  HostController planner;

  // The controllers in report order, by the name of their key.
  static constexpr std::array<std::pair<const char*, HostController HostBoundaryRun::*>, 3> Controllers() {
    return {{{"clone", &HostBoundaryRun::clone}, {"freeze_g", &HostBoundaryRun::freeze_g},
             {"planner", &HostBoundaryRun::planner}}};
  }
  static constexpr auto Fields() {
    using hpn::internal::JsonField;
    return std::tuple{JsonField{"controllers/clone", &HostBoundaryRun::clone},
                      JsonField{"controllers/freeze_g", &HostBoundaryRun::freeze_g},
                      JsonField{"controllers/planner", &HostBoundaryRun::planner}};
  }
};

// The runs over the pipeline seeds; report (kind "host_boundary") holds
// controllers.<name>.{intact, scrambled}.{success_rate, tracking_error} and
// controllers.<name>.tracking_ratio, with std:
//
//   HostBoundaryStudy s = RunHostBoundaryStudy(options, context);
//   s.Mean([](const HostBoundaryRun& r) { return r.planner.tracking_ratio; });
using HostBoundaryStudy = SeededRuns<HostBoundaryRun>;
HostBoundaryStudy RunHostBoundaryStudy(const HostBoundaryStudyOptions& options, const StudyContext& context = {});

}  // namespace hpn::studies

#endif  // HPN_STUDIES_HOST_BOUNDARY_STUDY_H_
