// %% [markdown]
// # Hello, posterior
//
// Three candidate pasts of one observed successor z', one physics factor: the posterior
// over the candidates is the softmax of l_phys (docs/method.md §2),
//
//     l_phys(m) = log N(z'; f(z_m, a_m), diag(sigma_f^2)),   p(m) = softmax_m l_phys(m).
//
// The physics is the arm7 world's own f (no learning), wrapped as a user would wrap their
// own model: any type with Predict, PredictBatch and noise() is a dynamics to hpn. The
// candidates: the true past, the true state with another operator's action, and a state
// nearby with the true action.
//
// Run: `hello_posterior [--seed S] [--quick] [--out DIR]`.

// %%
#include <stdexcept>
#include <string>
#include <vector>

#include "hpn/inference/factors.h"
#include "hpn/inference/posterior.h"
#include "hpn/models/arm7/arm7_world.h"
#include "notebook.h"

namespace {

// The arm7 simulator as a dynamics: its noise-free mean and its process noise.
struct Arm7Physics {
  hpn::models::Arm7Dynamics f;
  hpn::densities::DiagonalGaussian noise_model;

  int state_dim() const { return hpn::models::Arm7Dynamics::kStateDim; }
  int action_dim() const { return hpn::models::Arm7Dynamics::kStateDim; }
  template <typename T>
  void Predict(const T* state, const T* action, T* next_state) const {
    f.Mean(state, action, next_state);
  }
  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
    Eigen::MatrixXd next(states.rows(), states.cols());
    for (Eigen::Index i = 0; i < states.cols(); ++i) next.col(i) = f.Mean(states.col(i), actions.col(i));
    return next;
  }
  const hpn::densities::DiagonalGaussian& noise() const { return noise_model; }
};

}  // namespace

HPN_NOTEBOOK("hello_posterior",
             "# Hello, posterior\n\nThree candidate pasts of one observed next state, scored by one physics "
             "factor (docs/method.md §2): the posterior is the softmax of l_phys.") {
  nb.TakesNoWorld("the arm7 simulator's own physics");

  // %% [markdown]
  // ## 1. World: one transition of operator 0 and one action of operator 1

  // %%
  hpn::models::Arm7Options options;
  options.num_operators = 2;
  options.num_tasks = 1;
  options.episodes_per_operator_task = 1;
  if (nb.quick()) options.steps_per_episode = 30;
  const hpn::Dataset data = hpn::models::GenerateArm7(options, nb.seed());
  const hpn::Episode& mine = data.episodes[0];
  const hpn::Episode& other = data.episodes[1];
  const int t = 10;
  const Arm7Physics physics{
      hpn::models::Arm7Dynamics(options.physics),
      hpn::densities::DiagonalGaussian(Eigen::VectorXd::Constant(hpn::models::Arm7Dynamics::kStateDim,
                                                              options.physics.process_noise))};

  // %% [markdown]
  // ## 2. Candidates and the physics factor

  // %%
  const Eigen::VectorXd z = mine.states.col(t), a = mine.actions.col(t), next = mine.next_states.col(t);
  Eigen::VectorXd z_near = z;
  z_near[0] += 0.01;
  const std::vector<std::string> names = {"true past", "other operator's action", "nearby state"};
  const std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pasts = {{z, a}, {z, other.actions.col(t)}, {z_near, a}};
  const hpn::inference::PhysicsFactor factor(physics, next);
  Eigen::VectorXd log_joint(3);
  for (int m = 0; m < 3; ++m) {
    log_joint[m] = hpn::inference::LogLikelihood(factor, pasts[m].first.data(), pasts[m].second.data());
  }

  // %% [markdown]
  // ## 3. Posterior, table and what it says

  // %%
  const hpn::inference::Posterior p = hpn::inference::Posterior::FromLogJoint(log_joint);
  std::vector<std::vector<std::string>> rows;
  for (int m = 0; m < 3; ++m) {
    rows.push_back({names[m], hpn::notebook::Format(log_joint[m], 6), hpn::notebook::Format(p.Mass(m), 6)});
    nb.json()["candidates"].push_back(
        {{"name", names[m]}, {"log_joint", log_joint[m]}, {"log_posterior", p.log_probabilities()[m]}});
  }
  nb.json()["transition"] = t;
  nb.Table({"candidate", "log joint l_phys", "posterior"}, rows);
  const bool truth_wins = p.Argmax() == 0;
  nb.json()["outcome"] = {{"true_past_most_probable", truth_wins}};
  nb.Markdown(std::string("**Outcome.** ") +
              (truth_wins ? "The true past takes the posterior: at a fixed state a wrong action misses z' by many "
                            "noise sigmas, and a state 0.01 rad away does too."
                          : "A wrong candidate beats the true past here, which physics alone should not allow."));
  // The true past must win: physics alone rules out a wrong action at a fixed state.
  if (!truth_wins) throw std::runtime_error("a wrong candidate took the posterior; the physics factor is broken");
}
