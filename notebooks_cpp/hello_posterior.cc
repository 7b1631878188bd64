// %% [markdown]
// # Hello, posterior
//
// Three candidate pasts of one observed successor z', one physics factor: the posterior
// over the candidates is the softmax of l_phys (PROTOCOL §2),
//
//     l_phys(m) = log N(z'; f(z_m, a_m), diag(sigma_f^2)),   p(m) = softmax_m l_phys(m).
//
// The physics is the arm7 world's own f (no learning): the true past, the true state with
// another operator's action, and a state nearby with the true action. Run with
// `--out DIR` to write `DIR/report.json`.

// %%
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "hpn/inference/posterior.h"
#include "hpn/models/arm7_world.h"
#include "hpn/report.h"

namespace {
constexpr uint64_t kSeed = 0;
}

int Run(int argc, char** argv) {
  std::string out = "hello_posterior_report";
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
  }

  // %% [markdown]
  // ## 1. World: one transition of operator 0 and one action of operator 1

  // %%
  hpn::models::Arm7Options options;
  options.num_operators = 2;
  options.num_tasks = 1;
  options.episodes_per_operator_task = 1;
  const hpn::Dataset data = hpn::models::GenerateArm7(options, kSeed);
  const hpn::Episode& mine = data.episodes[0];
  const hpn::Episode& other = data.episodes[1];
  const int t = 10;
  const hpn::models::Arm7Dynamics f(options.physics);

  // %% [markdown]
  // ## 2. Candidates and the physics factor

  // %%
  const Eigen::VectorXd z = mine.states.col(t), a = mine.actions.col(t), next = mine.next_states.col(t);
  Eigen::VectorXd z_near = z;
  z_near[0] += 0.01;
  const std::vector<std::pair<std::string, std::pair<Eigen::VectorXd, Eigen::VectorXd>>> candidates = {
      {"true past", {z, a}}, {"other operator's action", {z, other.actions.col(t)}},
      {"nearby state", {z_near, a}}};
  const double sigma = options.physics.process_noise;
  Eigen::VectorXd log_joint(3);
  for (int m = 0; m < 3; ++m) {
    const Eigen::VectorXd r = (f.Mean(candidates[m].second.first, candidates[m].second.second) - next) / sigma;
    log_joint[m] = -0.5 * r.squaredNorm() - 7 * std::log(sigma * std::sqrt(2 * M_PI));
  }

  // %% [markdown]
  // ## 3. Posterior and report

  // %%
  const hpn::inference::Posterior p = hpn::inference::Posterior::FromLogJoint(log_joint);
  nlohmann::json report = {{"seed", kSeed}, {"transition", t}, {"candidates", nlohmann::json::array()}};
  for (int m = 0; m < 3; ++m) {
    std::printf("%-26s log joint %12.2f   posterior %.6f\n", candidates[m].first.c_str(), log_joint[m], p.Mass(m));
    report["candidates"].push_back({{"name", candidates[m].first},
                                    {"log_joint", log_joint[m]},
                                    {"log_posterior", p.log_probabilities()[m]}});
  }
  std::filesystem::create_directories(out);
  hpn::WriteJsonReport(report, std::filesystem::path(out) / "report.json");
  // The true past must win: physics alone rules out a wrong action at a fixed state.
  return p.Argmax() == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hello_posterior: error: %s\n", e.what());
    return 1;
  }
}
