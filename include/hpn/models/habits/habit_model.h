// hpn/models/habits/habit_model.h: a habit model of any density, the value the trainer
// returns and the model file holds (docs/method.md §1-2).
//
// One of GaussianHabits, MixtureHabits and FlowHabits (gaussian_habits.h,
// mixture_habits.h, flow_habits.h), each a Habits type of its own; HabitModel holds
// whichever the spec or the file names and gives their shared HabitLayout (dimensions,
// operators, noise) and what every density evaluates in double (PredictBatch,
// LogLikelihood). The scorer and the solvers take it through an hpn::inference::HabitsView,
// which reads alternatives() and so sees the density itself; or reach the density:
//
//   models::HabitModel g = models::LoadHabitModel("g.json");
//   inference::HabitsView view = g;                         // the scorer's way
//   if (const auto* mixture = g.get_if<models::MixtureHabits>()) mixture->mixture_head(0);
//
//   l_hab(k) = log p(a | z, u, k) = inference::HabitsView(g).LogLikelihood(k, states, commands, actions)
#ifndef HPN_MODELS_HABIT_MODEL_H_
#define HPN_MODELS_HABIT_MODEL_H_

#include <random>
#include <variant>

#include <Eigen/Core>

#include "hpn/models/habits/flow_habits.h"
#include "hpn/models/habits/gaussian_habits.h"
#include "hpn/models/habits/habit_layout.h"
#include "hpn/models/habits/mixture_habits.h"

namespace hpn::models {

class HabitModel {
 public:
  using Alternatives = std::variant<GaussianHabits, MixtureHabits, FlowHabits>;
  static constexpr int kAnyOperator = HabitLayout::kAnyOperator;

  HabitModel() = default;
  // The density spec.density names, its networks drawn from rng.
  HabitModel(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec,
             std::mt19937_64& rng);
  HabitModel(GaussianHabits habits) : habits_(std::move(habits)) {}  // NOLINT: a density is a habit model
  HabitModel(MixtureHabits habits) : habits_(std::move(habits)) {}   // NOLINT
  HabitModel(FlowHabits habits) : habits_(std::move(habits)) {}      // NOLINT

  // What every density shares.
  const HabitLayout& layout() const {
    return std::visit([](const auto& h) -> const HabitLayout& { return h; }, habits_);
  }
  HabitLayout& mutable_layout() {
    return std::visit([](auto& h) -> HabitLayout& { return h; }, habits_);
  }
  int state_dim() const { return layout().state_dim(); }
  int command_dim() const { return layout().command_dim(); }
  int action_dim() const { return layout().action_dim(); }
  int num_operators() const { return layout().num_operators(); }
  int input_dim() const { return layout().input_dim(); }
  const HabitSpec& spec() const { return layout().spec(); }
  bool pooled() const { return layout().pooled(); }
  HabitDensity density() const { return layout().density(); }
  int num_networks() const { return layout().num_networks(); }
  const densities::DiagonalGaussian& noise(int operator_id) const { return layout().noise(operator_id); }
  void set_noise(int operator_id, densities::DiagonalGaussian noise) { mutable_layout().set_noise(operator_id, std::move(noise)); }
  Eigen::MatrixXd Inputs(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    return layout().Inputs(operator_id, states, commands);
  }
  int NetworkIndex(int operator_id) const { return layout().NetworkIndex(operator_id); }
  Eigen::VectorXd OperatorCode(int operator_id) const { return layout().OperatorCode(operator_id); }

  // What every density evaluates in double, one column per sample: its point prediction
  // and log p(a | z, u, k). (The Jet members and the block evaluators are the densities'
  // own, reached through a HabitsView.)
  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    return std::visit([&](const auto& h) { return h.PredictBatch(operator_id, states, commands); }, habits_);
  }
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const {
    return std::visit([&](const auto& h) { return h.LogLikelihood(operator_id, states, commands, actions); }, habits_);
  }

  // The density, or nullptr if it is another.
  template <typename H>
  const H* get_if() const { return std::get_if<H>(&habits_); }
  template <typename H>
  H* get_if() { return std::get_if<H>(&habits_); }
  // For std::visit, and for hpn::inference::HabitsView.
  const Alternatives& alternatives() const { return habits_; }
  Alternatives& mutable_alternatives() { return habits_; }

 private:
  Alternatives habits_;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABIT_MODEL_H_
