// hpn/models/habits/habit_layout.h: what every habit density p(a | z, u, k) shares
// (docs/method.md §1-2): the spec it was built from, the dimensions, the K operators and
// how networks serve them, and a Gaussian noise summary per operator.
//
//   per operator   K networks, g_k([z; u])
//   pooled         one network g([z; u; e_k]) with e_k the one-hot code of operator k
//                  among K + 1 codes; its first layer's columns for e_k are the operator
//                  embedding. The last code, kAnyOperator, stands for "an operator we do
//                  not know": training gives it a share of every operator's samples, so
//                  it is the pooled habit prior.
//
// The densities themselves are GaussianHabits, MixtureHabits and FlowHabits, each a
// HabitLayout with its networks (gaussian_habits.h, mixture_habits.h, flow_habits.h).
// noise(k) is the Gaussian density's own S_k; for the other two it summarises the density
// for the readouts that need a spread (a mixture: fitted on the residuals around its
// mean; a flow: the held-out actions' spread).
#ifndef HPN_MODELS_HABITS_HABIT_LAYOUT_H_
#define HPN_MODELS_HABITS_HABIT_LAYOUT_H_

#include <vector>

#include <Eigen/Core>

#include "hpn/densities/diagonal_gaussian.h"
#include "hpn/internal/enum_names.h"
#include "hpn/models/networks/mlp.h"

namespace hpn::models {

enum class HabitDensity { kGaussian, kMixture, kFlow };
HPN_ENUM_NAMES(HabitDensity, ParseHabitDensity, "habit density", {HabitDensity::kGaussian, "gaussian"},
               {HabitDensity::kMixture, "mixture"}, {HabitDensity::kFlow, "flow"})

// What to build and train: the density and its networks.
struct HabitSpec {
  std::vector<int> hidden = {64, 64};
  Activation activation = Activation::kTanh;
  bool pooled = false;
  HabitDensity density = HabitDensity::kGaussian;
  int components = 3;       // mixture: C
  double min_sigma = 0.01;  // mixture: each component's scale floor, in standard deviations of the actions
  double flow_tolerance = 1e-5;  // flow: CVODE's rtol = atol when its log-density is solved
};

class HabitLayout {
 public:
  // The operator id that selects the pooled prior of a pooled model.
  static constexpr int kAnyOperator = -1;

  HabitLayout() = default;
  // Throws std::invalid_argument for a dimension, count or spec value that is not positive.
  HabitLayout(int state_dim, int command_dim, int action_dim, int num_operators, const HabitSpec& spec);

  int state_dim() const { return state_dim_; }
  int command_dim() const { return command_dim_; }
  int action_dim() const { return action_dim_; }
  int num_operators() const { return num_operators_; }
  // Rows of Inputs(): [z; u], and a pooled model's K + 1 operator code rows.
  int input_dim() const { return state_dim_ + command_dim_ + (spec_.pooled ? num_operators_ + 1 : 0); }
  const HabitSpec& spec() const { return spec_; }
  bool pooled() const { return spec_.pooled; }
  HabitDensity density() const { return spec_.density; }
  // Networks (flows): K of them per operator, one pooled.
  int num_networks() const { return spec_.pooled ? 1 : num_operators_; }

  // Noise of operator k (0..K-1), or of kAnyOperator for a pooled model.
  const densities::DiagonalGaussian& noise(int operator_id) const;
  void set_noise(int operator_id, densities::DiagonalGaussian noise);

  // The network inputs for operator k: [z; u] or [z; u; e_k]. Throws
  // std::invalid_argument for an operator the model does not know.
  Eigen::MatrixXd Inputs(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;
  // The same into a preallocated matrix (resized if its shape differs), so a hot loop
  // can reuse its memory.
  void FillInputs(int operator_id, const Eigen::Ref<const Eigen::MatrixXd>& states,
                  const Eigen::Ref<const Eigen::MatrixXd>& commands, Eigen::MatrixXd* inputs) const;
  // Which network serves operator k.
  int NetworkIndex(int operator_id) const;
  // The network inputs after [z; u]: empty per operator, the one-hot code of operator k
  // (kAnyOperator: the last of K + 1) for a pooled model.
  Eigen::VectorXd OperatorCode(int operator_id) const;
  // [z; u; code] of every column, the code repeated: Inputs for an evaluator that holds a
  // copy of operator k's code and no model.
  static Eigen::MatrixXd WithCode(const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                  const Eigen::VectorXd& code);

 protected:
  // One sample's network input [z; u] or [z; u; e_k]; T may be ceres::Jet.
  template <typename T>
  std::vector<T> NetworkInput(int operator_id, const T* state, const T* command) const {
    std::vector<T> x(state, state + state_dim_);
    x.insert(x.end(), command, command + command_dim_);
    for (double c : OperatorCode(operator_id)) x.push_back(T(c));
    return x;
  }
  // A batch's shapes against the model's, and its values finite (LogLikelihood's inputs).
  void CheckBatch(const char* function, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                  const Eigen::MatrixXd& actions) const;
  // Throws std::invalid_argument, naming `type`, unless the spec's density is `density`.
  static void RequireDensity(const char* type, const HabitSpec& spec, HabitDensity density);
  // The spec's network from input_dim() through its hidden widths to `output_dim`.
  MlpSpec NetworkSpec(int output_dim) const;

 private:
  void CheckOperator(const char* function, int operator_id) const;

  int state_dim_ = 0;
  int command_dim_ = 0;
  int action_dim_ = 0;
  int num_operators_ = 0;
  HabitSpec spec_;
  std::vector<densities::DiagonalGaussian> noise_;  // K entries, plus kAnyOperator's when pooled
};

}  // namespace hpn::models

#endif  // HPN_MODELS_HABITS_HABIT_LAYOUT_H_
