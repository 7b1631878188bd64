// hpn/models/habits/operator_style.h: what every hpn operator adds to its world's tracking
// action, a = g(h, z, u) (docs/method.md §6).
//
// A world's operator computes a deterministic tracking action a0 (arm7: towards the
// waypoint in task space; stack: the grip site towards the phase's sub-goal). Its style
// then makes it a person's:
//
//   a1 = smoothing a_prev + (1 - smoothing) a0
//   a  = a1 (or 0 while pausing) + tremor sin(2 pi f t + 0.9 j) + noise
//
// A pause starts with pause_probability per step and lasts pause_length steps. The
// world's operators compose an OperatorStyle (their habit attributes) and run their a0
// through one ActionPipeline (its memory: the previous a1 and the pause counter).
#ifndef HPN_MODELS_OPERATOR_STYLE_H_
#define HPN_MODELS_OPERATOR_STYLE_H_

#include <random>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace hpn::models {

struct OperatorStyle {
  double smoothing = 0.3;           // weight of the previous action, in [0, 1)
  double pause_probability = 0.01;  // chance per step of starting an idle stretch
  int pause_length = 5;             // steps
  double tremor_amplitude = 0.02;   // action units (rad/s)
  double tremor_frequency = 6.0;    // Hz
  double action_noise = 0.01;       // action units, std

  // Throws std::invalid_argument / std::domain_error naming `function` and the attribute.
  void Validate(const char* function) const;
  // Adds the style's attributes to a habit's JSON object (keys as the fields' names).
  void AddToJson(nlohmann::json& habit) const;
  // The style of a habit's JSON object. `read.template operator()<T>(habit, key)` reads
  // one value, reporting a missing or mistyped key in its caller's terms.
  template <typename Read>
  static OperatorStyle FromJson(const nlohmann::json& habit, Read&& read) {
    OperatorStyle s;
    s.smoothing = read.template operator()<double>(habit, "smoothing");
    s.pause_probability = read.template operator()<double>(habit, "pause_probability");
    s.pause_length = read.template operator()<int>(habit, "pause_length");
    s.tremor_amplitude = read.template operator()<double>(habit, "tremor_amplitude");
    s.tremor_frequency = read.template operator()<double>(habit, "tremor_frequency");
    s.action_noise = read.template operator()<double>(habit, "action_noise");
    return s;
  }
};

// An operator's a0 -> a, with its memory: one per episode.
class ActionPipeline {
 public:
  ActionPipeline(const OperatorStyle& style, int action_dim);

  // a for the tracking action a0 at `time` seconds into the episode: one uniform draw when
  // not pausing (does a pause start?), then one normal draw per dimension, in order.
  Eigen::VectorXd Apply(const Eigen::VectorXd& a0, double time, std::mt19937_64& rng);

 private:
  OperatorStyle style_;
  Eigen::VectorXd previous_action_;
  int pause_remaining_ = 0;
};

}  // namespace hpn::models

#endif  // HPN_MODELS_OPERATOR_STYLE_H_
