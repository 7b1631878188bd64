#include "hpn/studies/host_boundary_study.h"

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>

#include <ceres/ceres.h>
#include <tbb/parallel_for.h>

#include "hpn/internal/check.h"
#include "hpn/rng.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/worlds/stack.h"

namespace hpn::studies {

namespace {

using P = models::StackPhysics;

// residual(a) = [grip(f(z, [a; gripper])) - target; w a]: 3 + 7 values of 7 joint velocities.
struct PlannerResidual {
  const models::DynamicsModel* f;
  P* kinematics;
  const Eigen::VectorXd* z;
  Eigen::Vector3d target;
  double gripper = 1.0;
  double weight = 0.05;

  bool operator()(const double* joints, double* residual) const {
    Eigen::VectorXd a(P::kActionDim);
    for (int i = 0; i < P::kJoints; ++i) a[i] = joints[i];
    a[P::kJoints] = gripper;
    Eigen::VectorXd next(P::kStateDim);
    f->Predict(z->data(), a.data(), next.data());
    if (!next.allFinite()) return false;
    kinematics->SetState(next);
    const Eigen::Vector3d error = kinematics->GripPosition() - target;
    for (int i = 0; i < 3; ++i) residual[i] = error[i];
    for (int i = 0; i < P::kJoints; ++i) residual[3 + i] = weight * joints[i];
    return true;
  }
};

// Mean |grip(z'_t) - u_t's target| over an episode's steps (oracle or mid commands): where
// the action taken for u_t brought the grip site, against where u_t asked it to go.
double TrackingError(const Episode& e, P& kinematics) {
  double total = 0.0;
  for (int64_t t = 0; t < e.num_transitions(); ++t) {
    kinematics.SetState(e.next_states.col(t));
    total += (kinematics.GripPosition() - e.commands.col(t).head<3>()).norm();
  }
  return total / std::max<int64_t>(e.num_transitions(), 1);
}

}  // namespace

void HostBoundaryStudyOptions::Validate() const {
  constexpr const char* kFunction = "HostBoundaryStudyOptions";
  ClosedLoopAdaptationOptions::Validate(kFunction);
  hpn::internal::CheckNonNegative(kFunction, "planner_action_weight", planner_action_weight);
  hpn::internal::CheckPositive(kFunction, "planner_iterations", planner_iterations);
  const std::unique_ptr<worlds::World> world = stack.MakeWorld();
  const auto* stack_world = dynamic_cast<const worlds::Stack*>(world.get());
  if (stack_world == nullptr) {
    hpn::internal::ThrowInvalidArgument(kFunction, "stack.world",
                                        "is '" + world->name() + "', but the planner plans through the stack world's "
                                        "kinematics.");
  }
  if (stack_world->stack_options().command_level == models::CommandLevel::kCoarse) {
    hpn::internal::ThrowInvalidArgument(kFunction, "stack.world_options.command_level",
                                        "is coarse, but the planner and the tracking error need a target in u.");
  }
}

nlohmann::json HostBoundaryStudyOptions::ToJson() const {
  nlohmann::json j = ClosedLoopAdaptationOptions::ToJson();
  j["scramble"] = "f's weights permuted";
  j["planner_action_weight"] = planner_action_weight;
  j["planner_iterations"] = planner_iterations;
  return j;
}

models::DynamicsModel ScrambledDynamics(const models::DynamicsModel& f, uint64_t seed) {
  models::DynamicsModel scrambled = f;
  Eigen::VectorXd& w = scrambled.mutable_network().mutable_mlp().mutable_parameters();
  std::vector<double> values(w.data(), w.data() + w.size());
  std::mt19937_64 rng(seed);
  Shuffle(values, rng);
  w = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  return scrambled;
}

models::StackController OneStepPlanner(const models::DynamicsModel& f, const models::StackWorld& world,
                                       double action_weight, int iterations) {
  auto kinematics = std::make_shared<P>(world.options.physics, world.options.mjcf);
  return [&f, kinematics, action_weight, iterations](const Eigen::VectorXd& z, const Eigen::VectorXd& u) {
    auto* residual = new PlannerResidual{&f, kinematics.get(), &z, u.head<3>(), u[3] >= 0.5 ? 1.0 : 0.0, action_weight};
    double joints[P::kJoints] = {0, 0, 0, 0, 0, 0, 0};
    ceres::Problem problem;
    problem.AddResidualBlock(
        new ceres::NumericDiffCostFunction<PlannerResidual, ceres::CENTRAL, 3 + P::kJoints, P::kJoints>(residual),
        nullptr, joints);
    for (int i = 0; i < P::kJoints; ++i) {
      problem.SetParameterLowerBound(joints, i, -kinematics->velocity_limit()[i]);
      problem.SetParameterUpperBound(joints, i, kinematics->velocity_limit()[i]);
    }
    ceres::Solver::Options options;
    options.max_num_iterations = iterations;
    options.logging_type = ceres::SILENT;
    options.linear_solver_type = ceres::DENSE_QR;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    Eigen::VectorXd a(P::kActionDim);
    for (int i = 0; i < P::kJoints; ++i) a[i] = joints[i];
    a[P::kJoints] = residual->gripper;
    return a;
  };
}

HostBoundaryStudy RunHostBoundaryStudy(const HostBoundaryStudyOptions& options, const StudyContext& context) {
  options.Validate();
  constexpr auto controllers = HostBoundaryRun::Controllers();
  const int64_t total = static_cast<int64_t>(controllers.size() * 2);
  HostBoundaryStudy out = RepeatOverSeeds<HostBoundaryRun>(options.seeds, SeedScope::kPipeline, context.ranks, [&](uint64_t seed) {
    const StudyWorld w = MakeStudyWorld(options.stack, seed, {.f = true, .f_without_operator = -1}, context);
    const models::StackWorld drawn = dynamic_cast<const worlds::Stack&>(*w.world).Draw(seed);
    const std::unique_ptr<worlds::ClosedLoop> loop = w.world->ClosedLoopOf(seed);
    const models::DynamicsModel scrambled = ScrambledDynamics(*w.f, DeriveSeed(seed, 21));
    const TransitionTable demos = loop->Demonstrations(options.demonstrations, kStackDemonstrationIds).Flatten();
    const TransitionTable heldout = w.split.test.Flatten();
    HostBoundaryRun run;
    struct Cell {
      std::string controller;
      bool scrambled;
      HostCell& result;
    };
    std::vector<Cell> cells;
    for (const auto& [name, member] : controllers) {
      for (const bool s : {false, true}) cells.push_back({name, s, s ? (run.*member).scrambled : (run.*member).intact});
    }
    std::mutex progress;
    int64_t done = 0;
    tbb::parallel_for(size_t{0}, cells.size(), [&](size_t i) {
      Cell& cell = cells[i];
      const models::DynamicsModel& f = cell.scrambled ? scrambled : *w.f;
      std::optional<models::AdaptationResult> adapted;
      if (cell.controller != "planner") {
        models::AdaptationOptions adaptation = options.adaptation;
        adaptation.regime = cell.controller == "clone" ? models::AdaptationRegime::kClone : models::AdaptationRegime::kFreeze;
        adaptation.train.seed = seed;
        adaptation.train.epochs = EpochsForSteps(options.adaptation_steps, demos.size(), adaptation.train.batch_size);
        adapted = models::Adapt(f, demos, heldout, adaptation);
      }
      const ControllerFactory factory = [&](int64_t) {
        return adapted ? InterfaceController(adapted->interface)
                       : OneStepPlanner(f, drawn, options.planner_action_weight, options.planner_iterations);
      };
      const std::vector<Episode> episodes = RunClosedLoop(*loop, factory, options.evaluation_episodes, kStackEvaluationIds);
      P kinematics(drawn.options.physics, drawn.options.mjcf);
      double successes = 0.0, tracking = 0.0;
      for (const Episode& e : episodes) {
        successes += *e.success ? 1.0 : 0.0;
        tracking += TrackingError(e, kinematics);
      }
      cell.result = {successes / options.evaluation_episodes, tracking / options.evaluation_episodes};
      const std::lock_guard<std::mutex> lock(progress);
      context.Progress("host boundary", ++done, total);
    });
    for (const auto& [name, member] : controllers) {
      HostController& c = run.*member;
      c.tracking_ratio = c.scrambled.tracking_error / c.intact.tracking_error;
    }
    return run;
  });
  StampReport(out.report, "host_boundary", context.command.empty() ? "host_boundary" : context.command,
              options.ToJson());
  return out;
}

}  // namespace hpn::studies
