// Pose fitting (inverse kinematics): the pose Θ and global scale s minimising
//     Σ_k w_k ‖FK_k(Θ, s) − x_k‖²
// over J measured joint positions x_k (a NaN row = missing joint; optional weights w_k ≥ 0).
//
// Levenberg–Marquardt (Nielsen's damping update, Marquardt's diagonal scaling) with the analytic
// Jacobian. A perturbation δ of joint j's DoF coordinates moves its frame on the right,
// frame_j' = frame_j · exp((J_r(θ_j) δ)^) with J_r the SE(3) right Jacobian restricted to the mask's
// columns (exp(θ + δ) ≈ exp(θ)·exp(J_r(θ) δ)). Joints whose mask is a whole group (the 6-DoF base,
// 3-DoF ball joints) are instead stepped on the manifold, frame_j' = frame_j·exp(δ̂) (η = δ): in twist
// coordinates a base far from the origin would swing its translation when it rotates, turning the
// fish's roll into a long curved valley that LM crawls along. With η = (η_ω, η_ν) a joint k below j
// (or j itself) moves by
//     dp_k = R_j (η_ω × (frame_j⁻¹ p_k) + η_ν) = (R_j η_ω) × (p_k − t_j) + R_j η_ν.
// The scale column is ∂p_k/∂s = Σ over the bones b on the path base → k of R_parent(b)·offset_b
// (= (p_k − p_0)/s when the joints have no translational DoF).
//
// Initialisation (fit_init.hpp) is a direct geometric fit; with warm_start the previous frame's
// solution is tried too. The fit starts from the better of the two and, if it then ends above
// `restart_rms` (or does not converge), is redone from the other start; the better result is kept.
// So runs of identical frames converge at once and large jumps between frames do not trap it.
//
// Works for compile-time Skeleton and RuntimeSkeleton alike; no allocation per frame after the
// PoseFitter is built (its least-squares matrices are sized in the constructor).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "liex/kinematics/fit_init.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/kinematics/kinematic_model.hpp"
#include "liex/kinematics/pose.hpp"
#include "liex/lie/se3.hpp"
#include "liex/linalg/cholesky.hpp"

namespace liex {

template <class S = double>
struct FitOptions {
  /// Fit the global scale s (else keep `initial_scale`, or the model's scale when that is NaN).
  bool fit_scale = true;
  /// Starting / fixed scale; NaN = estimate from measured bone lengths (fit_scale) or model.scale().
  S initial_scale = std::numeric_limits<S>::quiet_NaN();
  int max_iterations = 100;
  /// Also try the previous call's solution as a starting point.
  bool warm_start = true;
  /// A fit whose RMS residual (mm) ends above this is redone from the other start; NaN = 1% of the
  /// skeleton's total bone length at the fitted scale.
  S restart_rms = std::numeric_limits<S>::quiet_NaN();
  /// Preferred direction of the base frame's z axis in measurement coordinates; resolves the roll
  /// of skeletons whose base-rigid joints are collinear. +z = toward the camera for camera
  /// coordinates with the object at z < 0 (the bii data).
  Eigen::Matrix<S, 3, 1> up = Eigen::Matrix<S, 3, 1>::UnitZ();
  /// Stop when the step is this small relative to the parameters...
  S step_tolerance = S(1e-12);
  /// ...or the cost drops by less than this fraction...
  S cost_tolerance = S(1e-10);
  /// ...or the RMS residual is below this fraction of the skeleton's length.
  S residual_tolerance = S(1e-13);
  S initial_lambda = S(1e-4);
};

template <KinematicModel M>
struct FitResult {
  using Scalar = typename M::Scalar;
  using Vector3 = typename M::Vector3;
  typename M::Params params;              ///< the fitted pose parameters
  Scalar scale = Scalar(1);               ///< the fitted global scale
  JointArray<M, Vector3> positions;       ///< fitted joint positions FK(Θ, s)
  JointArray<M, Scalar> residuals;        ///< ‖FK_k − x_k‖ per joint; NaN for missing joints
  Scalar rms_residual = Scalar(0), mean_residual = Scalar(0), max_residual = Scalar(0);
  int iterations = 0;                     ///< LM iterations (all starts together)
  int num_measured = 0;
  /// A stopping test held (tiny cost decrease or step, residual at working precision, or no
  /// decrease possible); false when max_iterations ran out first.
  bool converged = false;
  bool used_warm_start = false;           ///< the kept solution started from the previous frame

  SE3<Scalar> base(const M& model) const { return base_transform(model, params); }
};

template <KinematicModel M>
class PoseFitter {
 public:
  using S = typename M::Scalar;
  using Vector3 = typename M::Vector3;
  using Params = typename M::Params;
  using Options = FitOptions<S>;
  using Result = FitResult<M>;

  // The least-squares matrices are dynamic-size for every skeleton: they are sized once in the
  // constructor (no allocation per fit), and fixed-size ones of up to 60 × 28 made every program that
  // fits poses take minutes to compile, for no measurable speed-up.
  using Jacobian = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Residual = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using Normal = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Step = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  using Axes = Eigen::Matrix<S, 3, Eigen::Dynamic>;

  explicit PoseFitter(const M& model, Options options = {})
      : model_(model),
        options_(options),
        init_(model),
        frames_(make_joint_array<SE3<S>>(model)),
        dscale_(make_joint_array<Vector3>(model, Vector3::Zero())),
        weights_(make_joint_array<S>(model, S(0))),
        result_{zero_params(model), model.scale(), make_joint_array<Vector3>(model, Vector3::Zero()),
                make_joint_array<S>(model, S(0))},
        best_(result_),
        cur_(zero_params(model)),
        trial_(zero_params(model)),
        start_(zero_params(model)),
        other_(zero_params(model)),
        cholesky_(model.num_dofs() + 1) {
    const int nd = model.num_dofs(), np = nd + 1, nr = 3 * model.num_joints();
    jac_.setZero(nr, np);
    res_.setZero(nr);
    normal_.setZero(np, np);
    damped_.setZero(np, np);
    grad_.setZero(np);
    step_.setZero(np);
    diag_.setZero(np);
    axes_w_.setZero(3, nd);
    axes_v_.setZero(3, nd);
  }

  const M& model() const { return model_; }
  const Options& options() const { return options_; }
  Options& options() { return options_; }
  /// Forgets the previous solution (the next fit starts cold).
  void reset() { have_previous_ = false; }
  /// The last result.
  const Result& result() const { return result_; }

  /// Fits one frame of measured joint positions (measured.size() == num_joints; NaN = missing).
  /// `weights` (optional, same size) scale each joint's squared residual.
  const Result& fit(std::span<const Vector3> measured, std::span<const S> weights = {}) {
    const int measured_count = prepare(measured, weights);
    if (measured_count == 0) {
      // Nothing to fit: report NaN and keep the previous solution for the next frame.
      fill_empty_result();
      return result_;
    }

    // Starts: the cold initialisation and (optionally) the previous solution.
    S cold_scale = S(1);
    init_.initialise(measured, std::span<const S>(weights_), options_.fit_scale, options_.initial_scale, options_.up,
                     start_, cold_scale);
    const S cold_cost = evaluate(measured, start_, cold_scale);
    bool have_warm = options_.warm_start && have_previous_;
    S warm_scale = options_.fit_scale ? previous_scale_ : cold_scale;
    S warm_cost = std::numeric_limits<S>::infinity();
    if (have_warm) {
      other_ = previous_;
      warm_cost = evaluate(measured, other_, warm_scale);
    }
    const bool warm_first = have_warm && warm_cost < cold_cost;
    if (warm_first) std::swap(start_, other_);
    const S first_scale = warm_first ? warm_scale : cold_scale;
    const S second_scale = warm_first ? cold_scale : warm_scale;

    int total_iterations = 0;
    run(measured, start_, first_scale, measured_count, result_);
    result_.used_warm_start = warm_first;
    total_iterations += result_.iterations;
    if (have_warm && (!result_.converged || result_.rms_residual > restart_threshold(result_.scale))) {
      run(measured, other_, second_scale, measured_count, best_);
      best_.used_warm_start = !warm_first;
      total_iterations += best_.iterations;
      if (best_.rms_residual < result_.rms_residual) std::swap(result_, best_);
    }
    result_.iterations = total_iterations;
    previous_ = result_.params;
    previous_scale_ = result_.scale;
    have_previous_ = true;
    return result_;
  }

  /// Fits from a given starting pose and scale (no initialisation, no warm start).
  const Result& fit_from(std::span<const Vector3> measured, const Params& start, S start_scale,
                         std::span<const S> weights = {}) {
    const int measured_count = prepare(measured, weights);
    if (measured_count == 0) {
      fill_empty_result();
      return result_;
    }
    start_ = start;
    run(measured, start_, start_scale, measured_count, result_);
    result_.used_warm_start = false;
    return result_;
  }

  /// Joints whose motions form a group (full SE(3), or SO(3) = dof::rotation) are updated on the
  /// manifold, frame_j' = frame_j·exp(δ̂), so a rotation step turns about the joint's own origin
  /// whatever its twist coordinates are (e.g. the base far from the camera origin, where rotating in
  /// twist coordinates would also swing the translation); other masks step their coordinates.
  static constexpr bool on_manifold(DofMask mask) { return mask == dof::full || mask == dof::rotation; }

  /// trial = cur ⊕ step: the parameter update for a step in the Jacobian's coordinates (see linearize;
  /// step.head(num_dofs) is used). Coordinates add; full / rotation joints compose on the right.
  template <class Derived>
  void retract(const Params& cur, const Eigen::MatrixBase<Derived>& step, Params& trial) const {
    const int nd = model_.num_dofs();
    trial = cur + step.head(nd);
    for (int j = 0; j < model_.num_joints(); ++j) {
      const DofMask mask = model_.dof(j);
      if (on_manifold(mask)) {
        const int start = model_.dof_start(j);
        if (mask == dof::full) {
          const Twist<S> xi = (SE3<S>::exp(cur.template segment<6>(start)) *
                               SE3<S>::exp(step.template segment<6>(start))).log();
          trial.template segment<6>(start) = xi;
        } else {
          const Vector3 w = (SO3<S>::exp(cur.template segment<3>(start)) *
                             SO3<S>::exp(step.template segment<3>(start))).log();
          trial.template segment<3>(start) = w;
        }
        continue;
      }
      // Coordinates: keep rotation angles within [−π, π] when that stays inside the mask.
      if (!mask.has_rotation() || mask.has_translation()) continue;
      Twist<S> xi = joint_twist(model_, trial, j);
      const S angle = xi.template head<3>().norm();
      if (!(angle > S(std::numbers::pi))) continue;
      xi.template head<3>() *= (angle - S(2 * std::numbers::pi)) / angle;
      set_joint_twist(model_, trial, j, xi);
    }
  }

  /// Diagnostics: the weighted residual r (3J: √w_k (FK_k − x_k)) and its Jacobian (3J × (num_dofs + 1),
  /// the last column ∂/∂s; zero when the scale is fixed) at (params, scale). Columns of joints with
  /// on_manifold masks are derivatives along frame_j·exp(δ̂), i.e. for params ⊕ δ (retract).
  std::pair<const Residual&, const Jacobian&> linearize(std::span<const Vector3> measured, const Params& params, S scale,
                                                        std::span<const S> weights = {}) {
    prepare(measured, weights);
    evaluate(measured, params, scale);
    build_jacobian(params);
    return {res_, jac_};
  }

 private:
  // Validates sizes and sets weights_ (0 for missing joints); returns the number of measured joints.
  int prepare(std::span<const Vector3> measured, std::span<const S> weights) {
    const int n = model_.num_joints();
    if (static_cast<int>(measured.size()) != n)
      throw std::invalid_argument("PoseFitter::fit: expected " + std::to_string(n) + " joints, got " +
                                  std::to_string(measured.size()));
    if (!weights.empty() && static_cast<int>(weights.size()) != n)
      throw std::invalid_argument("PoseFitter::fit: expected " + std::to_string(n) + " weights, got " +
                                  std::to_string(weights.size()));
    int count = 0;
    for (int k = 0; k < n; ++k) {
      const std::size_t i = idx(k);
      S w = weights.empty() ? S(1) : weights[i];
      if (!(w > S(0)) || !std::isfinite(static_cast<double>(w)) || !measured[i].allFinite()) w = S(0);
      weights_[i] = w;
      count += w > S(0) ? 1 : 0;
    }
    return count;
  }
  static std::size_t idx(int j) { return static_cast<std::size_t>(j); }

  S restart_threshold(S scale) const {
    if (!std::isnan(static_cast<double>(options_.restart_rms))) return options_.restart_rms;
    return S(0.01) * scale * model_.total_length() / model_.scale();
  }

  void fill_empty_result() {
    const S nan = std::numeric_limits<S>::quiet_NaN();
    for (int k = 0; k < model_.num_joints(); ++k) {
      result_.residuals[idx(k)] = nan;
      result_.positions[idx(k)] = Vector3::Constant(nan);
    }
    result_.params.setConstant(nan);
    result_.scale = nan;
    result_.rms_residual = result_.mean_residual = result_.max_residual = nan;
    result_.iterations = 0;
    result_.num_measured = 0;
    result_.converged = false;
    result_.used_warm_start = false;
  }

  // FK at (p, s) into frames_; returns the weighted cost and fills res_.
  S evaluate(std::span<const Vector3> m, const Params& p, S s) {
    kinematics_detail::fk_range(model_, p, s, 0, model_.num_joints() - 1, std::span<SE3<S>>(frames_));
    S cost = S(0);
    for (int k = 0; k < model_.num_joints(); ++k) {
      const S w = weights_[idx(k)];
      if (w > S(0)) {
        const Vector3 d = std::sqrt(w) * (frames_[idx(k)].translation() - m[idx(k)]);
        res_.template segment<3>(3 * k) = d;
        cost += d.squaredNorm();
      } else {
        res_.template segment<3>(3 * k).setZero();
      }
    }
    return cost;
  }

  // Jacobian of res_ at the frames_ last evaluated (parameters p).
  void build_jacobian(const Params& p) {
    const int n = model_.num_joints();
    jac_.setZero();
    // World axes of every DoF column and the scale derivative of every joint position.
    for (int j = 0; j < n; ++j) {
      const int par = model_.parent(j);
      dscale_[idx(j)] = par < 0 ? Vector3::Zero()
                                : Vector3(dscale_[idx(par)] + frames_[idx(par)].so3() * model_.offset(j));
      const DofMask mask = model_.dof(j);
      if (mask.empty()) continue;
      const Eigen::Matrix<S, 3, 3> r = frames_[idx(j)].rotation();
      const int start = model_.dof_start(j);
      if (on_manifold(mask)) {  // the step is the body increment itself: E = I
        int k = 0;
        for (int c : mask.components()) {
          axes_w_.col(start + k) = c < 3 ? Vector3(r.col(c)) : Vector3::Zero();
          axes_v_.col(start + k) = c < 3 ? Vector3::Zero() : Vector3(r.col(c - 3));
          ++k;
        }
      } else if (mask.count() == 1) {  // one-parameter subgroup: J_r restricted to it is the generator
        const int c = mask.component_at(0);
        axes_w_.col(start) = c < 3 ? Vector3(r.col(c)) : Vector3::Zero();
        axes_v_.col(start) = c < 3 ? Vector3::Zero() : Vector3(r.col(c - 3));
      } else if (!mask.has_translation()) {
        const Twist<S> xi = joint_twist(model_, p, j);
        const Eigen::Matrix<S, 3, 3> jr = SO3<S>::right_jacobian(xi.template head<3>());
        int k = 0;
        for (int c : mask.components()) {
          axes_w_.col(start + k) = r * jr.col(c);
          axes_v_.col(start + k).setZero();
          ++k;
        }
      } else {
        const Eigen::Matrix<S, 6, 6> jr = SE3<S>::right_jacobian(joint_twist(model_, p, j));
        int k = 0;
        for (int c : mask.components()) {
          axes_w_.col(start + k) = r * jr.col(c).template head<3>();
          axes_v_.col(start + k) = r * jr.col(c).template tail<3>();
          ++k;
        }
      }
    }
    const int scale_col = model_.num_dofs();
    for (int k = 0; k < n; ++k) {
      const S w = weights_[idx(k)];
      if (!(w > S(0))) continue;
      const S sw = std::sqrt(w);
      const Vector3 pk = frames_[idx(k)].translation();
      for (int a = k; a >= 0; a = model_.parent(a)) {
        const int start = model_.dof_start(a), cnt = model_.dof(a).count();
        if (cnt == 0) continue;
        const Vector3 lever = pk - frames_[idx(a)].translation();
        for (int c = start; c < start + cnt; ++c)
          jac_.template block<3, 1>(3 * k, c) =
              sw * (Vector3(axes_w_.col(c)).cross(lever) + Vector3(axes_v_.col(c)));
      }
      if (options_.fit_scale) jac_.template block<3, 1>(3 * k, scale_col) = sw * dscale_[idx(k)];
    }
  }

  void run(std::span<const Vector3> m, const Params& start, S start_scale, int measured_count, Result& out) {
    const int nd = model_.num_dofs();
    cur_ = start;
    S scale = start_scale;
    const S length = std::max(scale * model_.total_length() / model_.scale(), std::numeric_limits<S>::min());
    const S abs_tol = options_.residual_tolerance * length;
    const S abs_cost = S(measured_count) * abs_tol * abs_tol;
    S cost = evaluate(m, cur_, scale);
    build_jacobian(cur_);
    S lambda = options_.initial_lambda;
    S nu = S(2);
    bool converged = cost <= abs_cost;
    int it = 0;
    while (!converged && it < options_.max_iterations) {
      ++it;
      // Coefficient-wise products (lazyProduct): these sizes gain nothing from Eigen's GEMM kernels.
      normal_.noalias() = jac_.transpose().lazyProduct(jac_);
      grad_.noalias() = jac_.transpose().lazyProduct(res_);
      if (!options_.fit_scale) {
        normal_.row(nd).setZero();
        normal_.col(nd).setZero();
        normal_(nd, nd) = S(1);
        grad_(nd) = S(0);
      }
      const S dmax = std::max(normal_.diagonal().maxCoeff(), std::numeric_limits<S>::min());
      diag_ = normal_.diagonal().cwiseMax(S(1e-9) * dmax);
      bool accepted = false;
      for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
        damped_ = normal_;
        damped_.diagonal() += lambda * diag_;
        // λ·diag > 0 makes the damped matrix positive definite; a failed factorisation gives a
        // NaN step, which raises λ below.
        cholesky_.compute(damped_);
        cholesky_.solve(grad_, step_);  // (J^T J + λ diag) step = −grad, solved for +grad and negated
        step_ = -step_;
        if (!step_.allFinite()) {
          lambda *= nu;
          nu *= S(2);
          continue;
        }
        const S trial_scale = options_.fit_scale ? scale + step_(nd) : scale;
        const S predicted = -grad_.dot(step_) + lambda * step_.dot(diag_.cwiseProduct(step_));
        if (!(trial_scale > S(0))) {
          lambda *= nu;
          nu *= S(2);
          continue;
        }
        retract(cur_, step_, trial_);
        const S trial_cost = evaluate(m, trial_, trial_scale);
        const S rho = predicted > S(0) ? (cost - trial_cost) / predicted : S(-1);
        if (trial_cost < cost && rho > S(0)) {
          accepted = true;
          const S step_norm = step_.norm();
          const S x_norm = cur_.norm() + std::abs(scale);
          const S decrease = cost - trial_cost;
          cur_ = trial_;
          scale = trial_scale;
          const S old_cost = cost;
          cost = trial_cost;
          build_jacobian(cur_);
          const S q = S(2) * rho - S(1);
          lambda *= std::max(S(1) / S(3), S(1) - q * q * q);
          nu = S(2);
          if (cost <= abs_cost || step_norm <= options_.step_tolerance * (x_norm + options_.step_tolerance) ||
              decrease <= options_.cost_tolerance * old_cost)
            converged = true;
        } else {
          lambda *= nu;
          nu *= S(2);
        }
      }
      // No decrease possible from here: a stationary point to working precision.
      if (!accepted) {
        converged = true;
        evaluate(m, cur_, scale);
      }
    }
    finish(m, scale, it, converged, measured_count, out);
  }

  void finish(std::span<const Vector3> m, S scale, int iterations, bool converged, int measured_count, Result& out) {
    // frames_ hold FK(cur_, scale) here.
    out.params = cur_;
    out.scale = scale;
    S sum = S(0), sum_sq = S(0), mx = S(0);
    for (int k = 0; k < model_.num_joints(); ++k) {
      const Vector3 pk = frames_[idx(k)].translation();
      out.positions[idx(k)] = pk;
      if (weights_[idx(k)] > S(0)) {
        const S e = (pk - m[idx(k)]).norm();
        out.residuals[idx(k)] = e;
        sum += e;
        sum_sq += e * e;
        mx = std::max(mx, e);
      } else {
        out.residuals[idx(k)] = std::numeric_limits<S>::quiet_NaN();
      }
    }
    out.mean_residual = sum / S(measured_count);
    out.rms_residual = std::sqrt(sum_sq / S(measured_count));
    out.max_residual = mx;
    out.iterations = iterations;
    out.converged = converged;
    out.num_measured = measured_count;
  }

  M model_;
  Options options_;
  PoseInitializer<M> init_;
  JointArray<M, SE3<S>> frames_;
  JointArray<M, Vector3> dscale_;
  JointArray<M, S> weights_;
  Result result_, best_;
  Params cur_, trial_, start_, other_;
  Params previous_;
  S previous_scale_ = S(1);
  bool have_previous_ = false;
  Jacobian jac_;
  Residual res_;
  Normal normal_, damped_;
  Step grad_, step_, diag_;
  Axes axes_w_, axes_v_;
  DenseCholesky<S> cholesky_;
};

/// One-shot convenience: fits one frame with a fresh fitter (allocates for runtime models).
template <KinematicModel M>
FitResult<M> fit_pose(const M& model, std::span<const typename M::Vector3> measured,
                      FitOptions<typename M::Scalar> options = {}, std::span<const typename M::Scalar> weights = {}) {
  options.warm_start = false;
  PoseFitter<M> fitter(model, options);
  return fitter.fit(measured, weights);
}

}  // namespace liex
