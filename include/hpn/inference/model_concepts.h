// hpn/inference/model_concepts.h: the shapes through which inference reaches models.
//
// Inference never needs hpn's own model classes. A dynamics is anything that maps
// (state, action) to a next state and carries a noise model; a set of habits maps
// (operator k, state, command) to an action, with a noise model per operator:
//
//   struct MyDynamics {                                     // satisfies hpn::inference::Dynamics
//     int state_dim() const;  int action_dim() const;
//     template <typename T>                                 // T = double and ceres::Jet
//     void Predict(const T* state, const T* action, T* next_state) const;
//     Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
//     const hpn::densities::DiagonalGaussian& noise() const;
//   };
//   struct MyHabits {                                       // satisfies hpn::inference::Habits
//     int state_dim() const;  int command_dim() const;  int action_dim() const;  int num_operators() const;
//     template <typename T>                                 // T = double (and ceres::Jet, see below)
//     void Predict(int operator_id, const T* state, const T* command, T* action) const;
//     Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const;
//     const hpn::densities::DiagonalGaussian& noise(int operator_id) const;
//   };
//
// Batches hold one sample per column. A pooled prior is operator kAnyOperator (-1) of a
// pooled habits model. A type may also offer MakeBlockPredictor<Scalar>() (dynamics) or
// MakeBlockPredictor<Scalar>(k) (habits), as hpn's models do, for a faster batched path
// with an analytic Jacobian; otherwise PredictBatch serves.
//
// Habits are Gaussian around Predict unless the type says otherwise: a type with another
// density (hpn's mixture and flow habits) offers
//
//     bool is_gaussian() const;                             // false
//     template <typename T> T LogDensity(int k, const T* z, const T* u, const T* a) const;
//     double LogDensityBound(int k) const;                  // >= LogDensity everywhere (may be +inf)
//     template <typename Scalar>
//     std::unique_ptr<hpn::densities::BlockLogDensity<Scalar>> MakeBlockLogDensity(int k) const;
//
// and HabitsView reads its density through them (noise(k) then only summarises it).
// Predict and LogDensity on ceres::Jet are optional: a type without them (a flow, whose
// density is an ODE) serves the scorer and operator identification, not the
// least-squares solvers (HabitsView::has_derivatives() says which). A type that holds one
// of several habit types (hpn's HabitModel) offers alternatives(), a reference to a
// std::variant of Habits types, and converts as the one it holds.
//
// DynamicsView and HabitsView are non-owning, copyable references to any such type (the
// model must outlive them). Every inference entry point takes them, so a DynamicsModel,
// a HabitModel or a user's own type converts implicitly:
//
//   hpn::inference::ScoreReverse(my_dynamics, my_habits, nullptr, test, options);
#ifndef HPN_INFERENCE_MODEL_CONCEPTS_H_
#define HPN_INFERENCE_MODEL_CONCEPTS_H_

#include <ceres/jet.h>

#include <concepts>
#include <stdexcept>
#include <memory>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "hpn/densities/block_log_density.h"
#include "hpn/densities/block_predictor.h"
#include "hpn/densities/diagonal_gaussian.h"

namespace hpn::inference {

// The operator id of a pooled habits model's pooled prior ("an operator we do not know").
inline constexpr int kAnyOperator = -1;

// The Jet hpn's own Ceres problems differentiate with (their dynamic autodiff stride).
inline constexpr int kJetStride = 8;
using Jet = ceres::Jet<double, kJetStride>;

template <typename D>
concept Dynamics = requires(const D& f, const double* x, double* y, const Jet* xj, Jet* yj, const Eigen::MatrixXd& m) {
  { f.state_dim() } -> std::convertible_to<int>;
  { f.action_dim() } -> std::convertible_to<int>;
  f.Predict(x, x, y);
  f.Predict(xj, xj, yj);
  { f.PredictBatch(m, m) } -> std::convertible_to<Eigen::MatrixXd>;
  { f.noise() } -> std::convertible_to<const densities::DiagonalGaussian&>;
};

template <typename H>
concept Habits = requires(const H& g, int k, const double* x, double* y, const Eigen::MatrixXd& m) {
  { g.state_dim() } -> std::convertible_to<int>;
  { g.command_dim() } -> std::convertible_to<int>;
  { g.action_dim() } -> std::convertible_to<int>;
  { g.num_operators() } -> std::convertible_to<int>;
  g.Predict(k, x, x, y);
  { g.PredictBatch(k, m, m) } -> std::convertible_to<Eigen::MatrixXd>;
  { g.noise(k) } -> std::convertible_to<const densities::DiagonalGaussian&>;
};

class DynamicsView {
 public:
  template <typename D>
    requires Dynamics<D> && (!std::same_as<std::remove_cvref_t<D>, DynamicsView>)
  DynamicsView(const D& dynamics) : object_(&dynamics), vtable_(&kVTable<D>) {}  // NOLINT: implicit by design

  int state_dim() const { return vtable_->state_dim(object_); }
  int action_dim() const { return vtable_->action_dim(object_); }
  void Predict(const double* state, const double* action, double* next_state) const {
    vtable_->predict(object_, state, action, next_state);
  }
  void Predict(const Jet* state, const Jet* action, Jet* next_state) const {
    vtable_->predict_jet(object_, state, action, next_state);
  }
  Eigen::MatrixXd PredictBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const {
    return vtable_->predict_batch(object_, states, actions);
  }
  const densities::DiagonalGaussian& noise() const { return vtable_->noise(object_); }
  template <typename Scalar>
  std::unique_ptr<densities::BlockPredictor<Scalar>> MakeBlockPredictor() const {
    if constexpr (std::is_same_v<Scalar, float>) return vtable_->block_f32(object_);
    else return vtable_->block_f64(object_);
  }

 private:
  struct VTable {
    int (*state_dim)(const void*);
    int (*action_dim)(const void*);
    void (*predict)(const void*, const double*, const double*, double*);
    void (*predict_jet)(const void*, const Jet*, const Jet*, Jet*);
    Eigen::MatrixXd (*predict_batch)(const void*, const Eigen::MatrixXd&, const Eigen::MatrixXd&);
    const densities::DiagonalGaussian& (*noise)(const void*);
    std::unique_ptr<densities::BlockPredictor<float>> (*block_f32)(const void*);
    std::unique_ptr<densities::BlockPredictor<double>> (*block_f64)(const void*);
  };

  template <typename Scalar, typename D>
  static std::unique_ptr<densities::BlockPredictor<Scalar>> BlockOf(const void* p) {
    const D& f = *static_cast<const D*>(p);
    if constexpr (requires { f.template MakeBlockPredictor<Scalar>(); }) {
      return f.template MakeBlockPredictor<Scalar>();
    } else {
      return densities::MakeFunctionPredictor<Scalar>(
          [&f](const Eigen::MatrixXd& z, const Eigen::MatrixXd& a) { return Eigen::MatrixXd(f.PredictBatch(z, a)); });
    }
  }

  template <typename D>
  static constexpr VTable kVTable = {
      [](const void* p) { return static_cast<int>(static_cast<const D*>(p)->state_dim()); },
      [](const void* p) { return static_cast<int>(static_cast<const D*>(p)->action_dim()); },
      [](const void* p, const double* z, const double* a, double* n) { static_cast<const D*>(p)->Predict(z, a, n); },
      [](const void* p, const Jet* z, const Jet* a, Jet* n) { static_cast<const D*>(p)->Predict(z, a, n); },
      [](const void* p, const Eigen::MatrixXd& z, const Eigen::MatrixXd& a) {
        return Eigen::MatrixXd(static_cast<const D*>(p)->PredictBatch(z, a));
      },
      [](const void* p) -> const densities::DiagonalGaussian& { return static_cast<const D*>(p)->noise(); },
      &BlockOf<float, D>,
      &BlockOf<double, D>,
  };

  const void* object_;
  const VTable* vtable_;
};

// A type holding one of several Habits types: alternatives() is a reference to a
// std::variant of them (a reference: the view points into it).
template <typename V>
inline constexpr bool kVariantOfHabits = false;
template <typename... Hs>
inline constexpr bool kVariantOfHabits<std::variant<Hs...>> = (Habits<Hs> && ...);
template <typename H>
concept HabitsAlternatives =
    requires(const H& g) { g.alternatives(); } &&
    std::is_lvalue_reference_v<decltype(std::declval<const H&>().alternatives())> &&
    kVariantOfHabits<std::remove_cvref_t<decltype(std::declval<const H&>().alternatives())>>;

class HabitsView {
 public:
  template <typename H>
    requires Habits<H> && (!std::same_as<std::remove_cvref_t<H>, HabitsView>)
  HabitsView(const H& habits) : object_(&habits), vtable_(&kVTable<H>) {}  // NOLINT: implicit by design
  // The habits type the holder holds now: the view reads that object, so the holder must
  // outlive the view and keep holding it (not be assigned another density meanwhile).
  template <typename H>
    requires HabitsAlternatives<H> && (!Habits<H>)
  HabitsView(const H& holder)  // NOLINT: implicit by design
      : HabitsView(std::visit([](const auto& habits) { return HabitsView(habits); }, holder.alternatives())) {}

  int state_dim() const { return vtable_->dims(object_, 0); }
  int command_dim() const { return vtable_->dims(object_, 1); }
  int action_dim() const { return vtable_->dims(object_, 2); }
  int num_operators() const { return vtable_->dims(object_, 3); }
  void Predict(int operator_id, const double* state, const double* command, double* action) const {
    vtable_->predict(object_, operator_id, state, command, action);
  }
  void Predict(int operator_id, const Jet* state, const Jet* command, Jet* action) const {
    vtable_->predict_jet(object_, operator_id, state, command, action);
  }
  Eigen::MatrixXd PredictBatch(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands) const {
    return vtable_->predict_batch(object_, operator_id, states, commands);
  }
  const densities::DiagonalGaussian& noise(int operator_id) const { return vtable_->noise(object_, operator_id); }
  template <typename Scalar>
  std::unique_ptr<densities::BlockPredictor<Scalar>> MakeBlockPredictor(int operator_id) const {
    if constexpr (std::is_same_v<Scalar, float>) return vtable_->block_f32(object_, operator_id);
    else return vtable_->block_f64(object_, operator_id);
  }

  // The habit's density: Gaussian around Predict, or the type's own.
  bool is_gaussian() const { return vtable_->is_gaussian(object_); }
  // Whether Predict and LogDensity take ceres::Jet (the least-squares solvers need them);
  // without, those overloads throw std::invalid_argument.
  bool has_derivatives() const { return vtable_->has_derivatives; }
  double LogDensity(int operator_id, const double* state, const double* command, const double* action) const {
    return vtable_->log_density(object_, operator_id, state, command, action);
  }
  Jet LogDensity(int operator_id, const Jet* state, const Jet* command, const Jet* action) const {
    return vtable_->log_density_jet(object_, operator_id, state, command, action);
  }
  double LogDensityBound(int operator_id) const { return vtable_->log_density_bound(object_, operator_id); }
  template <typename Scalar>
  std::unique_ptr<densities::BlockLogDensity<Scalar>> MakeBlockLogDensity(int operator_id) const {
    if constexpr (std::is_same_v<Scalar, float>) return vtable_->density_f32(object_, operator_id);
    else return vtable_->density_f64(object_, operator_id);
  }
  // log p(a | z, u, k) of every column, in double (the type's LogLikelihood where it has one).
  Eigen::VectorXd LogLikelihood(int operator_id, const Eigen::MatrixXd& states, const Eigen::MatrixXd& commands,
                                const Eigen::MatrixXd& actions) const {
    return vtable_->log_likelihood(object_, operator_id, states, commands, actions);
  }

 private:
  struct VTable {
    int (*dims)(const void*, int which);
    void (*predict)(const void*, int, const double*, const double*, double*);
    void (*predict_jet)(const void*, int, const Jet*, const Jet*, Jet*);
    Eigen::MatrixXd (*predict_batch)(const void*, int, const Eigen::MatrixXd&, const Eigen::MatrixXd&);
    const densities::DiagonalGaussian& (*noise)(const void*, int);
    std::unique_ptr<densities::BlockPredictor<float>> (*block_f32)(const void*, int);
    std::unique_ptr<densities::BlockPredictor<double>> (*block_f64)(const void*, int);
    bool (*is_gaussian)(const void*);
    bool has_derivatives;
    double (*log_density)(const void*, int, const double*, const double*, const double*);
    Jet (*log_density_jet)(const void*, int, const Jet*, const Jet*, const Jet*);
    double (*log_density_bound)(const void*, int);
    std::unique_ptr<densities::BlockLogDensity<float>> (*density_f32)(const void*, int);
    std::unique_ptr<densities::BlockLogDensity<double>> (*density_f64)(const void*, int);
    Eigen::VectorXd (*log_likelihood)(const void*, int, const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                      const Eigen::MatrixXd&);
  };

  template <typename H>
  static constexpr bool kOwnDensity = requires(const H& g) {
    { g.is_gaussian() } -> std::convertible_to<bool>;
  };
  // Jet members, for the least-squares solvers.
  template <typename H>
  static constexpr bool kDerivatives = requires(const H& g, int k, const Jet* xj, Jet* yj) {
    g.Predict(k, xj, xj, yj);
  } && (!kOwnDensity<H> || requires(const H& g, int k, const Jet* xj) { g.LogDensity(k, xj, xj, xj); });
  [[noreturn]] static void ThrowNoDerivatives() {
    throw std::invalid_argument(
        "this habit has no derivatives (no ceres::Jet members; a flow's density is an ODE solve): MAP and feasible "
        "pasts need a habit with them, e.g. hpn's gaussian or mixture density.");
  }

  template <typename T, typename H>
  static T LogDensityOf(const void* p, int k, const T* z, const T* u, const T* a) {
    const H& g = *static_cast<const H*>(p);
    if constexpr (!std::is_same_v<T, double> && !kDerivatives<H>) {
      ThrowNoDerivatives();
    } else if constexpr (kOwnDensity<H>) {
      return g.LogDensity(k, z, u, a);
    } else {
      std::vector<T> r(g.action_dim());
      g.Predict(k, z, u, r.data());
      for (size_t i = 0; i < r.size(); ++i) r[i] = a[i] - r[i];  // r = a - g_k(z, u)
      return g.noise(k).LogDensityOfResidual(r.data());
    }
  }

  template <typename Scalar, typename H>
  static std::unique_ptr<densities::BlockLogDensity<Scalar>> DensityOf(const void* p, int k) {
    const H& g = *static_cast<const H*>(p);
    if constexpr (kOwnDensity<H>) {
      return g.template MakeBlockLogDensity<Scalar>(k);
    } else {
      return std::make_unique<densities::GaussianBlockLogDensity<Scalar>>(BlockOf<Scalar, H>(p, k), g.noise(k));
    }
  }

  template <typename Scalar, typename H>
  static std::unique_ptr<densities::BlockPredictor<Scalar>> BlockOf(const void* p, int k) {
    const H& g = *static_cast<const H*>(p);
    if constexpr (requires { g.template MakeBlockPredictor<Scalar>(k); }) {
      return g.template MakeBlockPredictor<Scalar>(k);
    } else {
      return densities::MakeFunctionPredictor<Scalar>(
          [&g, k](const Eigen::MatrixXd& z, const Eigen::MatrixXd& u) { return Eigen::MatrixXd(g.PredictBatch(k, z, u)); });
    }
  }

  template <typename H>
  static constexpr VTable kVTable = {
      [](const void* p, int which) {
        const H& g = *static_cast<const H*>(p);
        const int dims[] = {static_cast<int>(g.state_dim()), static_cast<int>(g.command_dim()),
                            static_cast<int>(g.action_dim()), static_cast<int>(g.num_operators())};
        return dims[which];
      },
      [](const void* p, int k, const double* z, const double* u, double* a) { static_cast<const H*>(p)->Predict(k, z, u, a); },
      [](const void* p, int k, const Jet* z, const Jet* u, Jet* a) {
        if constexpr (kDerivatives<H>) {
          static_cast<const H*>(p)->Predict(k, z, u, a);
        } else {
          ThrowNoDerivatives();
        }
      },
      [](const void* p, int k, const Eigen::MatrixXd& z, const Eigen::MatrixXd& u) {
        return Eigen::MatrixXd(static_cast<const H*>(p)->PredictBatch(k, z, u));
      },
      [](const void* p, int k) -> const densities::DiagonalGaussian& { return static_cast<const H*>(p)->noise(k); },
      &BlockOf<float, H>,
      &BlockOf<double, H>,
      [](const void* p) {
        if constexpr (kOwnDensity<H>) return static_cast<bool>(static_cast<const H*>(p)->is_gaussian());
        else return true;
      },
      kDerivatives<H>,
      &LogDensityOf<double, H>,
      &LogDensityOf<Jet, H>,
      [](const void* p, int k) {
        const H& g = *static_cast<const H*>(p);
        if constexpr (kOwnDensity<H>) return static_cast<double>(g.LogDensityBound(k));
        else return g.noise(k).log_normalizer();
      },
      &DensityOf<float, H>,
      &DensityOf<double, H>,
      [](const void* p, int k, const Eigen::MatrixXd& z, const Eigen::MatrixXd& u, const Eigen::MatrixXd& a) {
        const H& g = *static_cast<const H*>(p);
        if constexpr (requires { g.LogLikelihood(k, z, u, a); }) {
          return Eigen::VectorXd(g.LogLikelihood(k, z, u, a));
        } else {
          Eigen::VectorXd out(z.cols());
          DensityOf<double, H>(p, k)->Evaluate(z, u, a, out);
          return out;
        }
      },
  };

  const void* object_;
  const VTable* vtable_;
};

}  // namespace hpn::inference

#endif  // HPN_INFERENCE_MODEL_CONCEPTS_H_
