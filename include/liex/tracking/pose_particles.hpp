// The particle model of the Lie-X tracker (paper Algorithm 3): a particle is a full articulated pose;
// these are the Transition, Likelihood and Estimator plug-ins of the generic ParticleFilter.
//
//   * PoseParticleTransition — (2) propagate: the base joint takes one step of the left-invariant
//     Brownian motion on SE(3), g ← g·exp(√δ ξ), ξ ~ N(0, C) (Eq. brownianMotionGeodesic at τ = δ),
//     optionally the scale a log-normal step; the remaining joints are then obtained by the trained
//     cascade's stages for those joints (Eq. OneStepUpdate, "the same inference machinery as in
//     pose estimation"). By default the non-base joints restart from the home pose, exactly as the
//     cascade sees them in estimation after its base stages (JointStart::home); JointStart::particle
//     keeps the particle's previous joint angles as the cascade's start. Last, the learned metric
//     R_m scores the propagated pose: m = predicted mean joint error (mm), stored in the particle
//     (with a head/tail check R_o, as in estimation, its expected error given P(reversed)).
//   * MetricLikelihood — (3) measure: log π = −m²/(2σ²) (Eq. pi_evaluate; the shared factor
//     1/(√(2π)σ) is dropped, the filter normalises, Eq. pi_normalize).
//   * PoseParticleEstimator — (4) estimate, Eq. tracking_finalPose done on the group: the weighted
//     Karcher mean of the base SE(3) transforms, the weighted mean of the 3D joint positions, the
//     weighted mean of the non-base joint parameters (angles of 1–2 DoF joints, a vector space),
//     and the weighted geometric mean of the scale. The mean pose (mean base + mean joint
//     parameters + mean scale) is written into the filter's estimate; the mean joint positions,
//     the best particle and its error are kept in the estimator.
//
// All per-particle work is allocation-free for compile-time skeletons (the metric's anchor scratch
// is a stack array); runtime skeletons use one thread_local scratch vector per thread.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "liex/estimation/head_tail_check.hpp"
#include "liex/estimation/metric.hpp"
#include "liex/lie/brownian.hpp"
#include "liex/lie/mean.hpp"

namespace liex::tracking {

/// One particle s_t^(i): a pose candidate (parameters, scale, joint frames) and its predicted error.
template <KinematicModel M>
struct PoseParticle {
  PoseCandidate<M> pose;
  float error_mm = std::numeric_limits<float>::quiet_NaN();  ///< m = R_m's prediction, set by propagate
};

/// Where the cascade's non-base stages start from in propagate.
enum class JointStart {
  home,      ///< non-base joints reset to the home pose (the paper's "same inference machinery")
  particle,  ///< the particle's previous joint parameters
};

namespace pose_particles_detail {

/// Scratch of `Batch` × num_joints feature anchors for the metric: on the stack for compile-time
/// skeletons, one thread_local buffer per thread for runtime ones.
template <KinematicModel M, int Batch>
struct AnchorScratch {
  std::array<FeatureAnchor, static_cast<std::size_t>(Batch * (M::compile_time_joints >= 0 ? M::compile_time_joints : 1))> a;
  explicit AnchorScratch(const M&) {}
  FeatureAnchor* data() { return a.data(); }
};

template <KinematicModel M, int Batch>
  requires(M::compile_time_joints < 0)
struct AnchorScratch<M, Batch> {
  FeatureAnchor* p;
  explicit AnchorScratch(const M& model) {
    thread_local std::vector<FeatureAnchor> buffer;
    const auto need = static_cast<std::size_t>(Batch) * static_cast<std::size_t>(model.num_joints());
    if (buffer.size() < need) buffer.resize(need);
    p = buffer.data();
  }
  FeatureAnchor* data() { return p; }
};

}  // namespace pose_particles_detail

/// The index k of the first entry of the cumulative weights `cdf` with x < cdf[k] (the last index
/// when there is none): draws from the weights with x ~ U(0, cdf.back()).
inline std::size_t index_in_cdf(std::span<const double> cdf, double x) {
  std::size_t k = 0;
  while (k + 1 < cdf.size() && !(x < cdf[k])) ++k;
  return k;
}

/// Sets every non-base joint parameter to zero (the home pose of the limbs).
template <KinematicModel M>
void reset_non_base_joints(const M& model, typename M::Params& params) {
  for (int j = 1; j < model.num_joints(); ++j)
    for (int k = 0; k < model.dof(j).count(); ++k) params(model.dof_start(j) + k) = 0;
}

/// (2) propagate + R_m scoring. Callable concurrently (all members are read-only).
template <KinematicModel M, class CascadeLearner, class MetricLearner>
struct PoseParticleTransition {
  using S = typename M::Scalar;
  const M* model = nullptr;
  const Cascade<M, CascadeLearner>* cascade = nullptr;
  const LearnedMetric<M, MetricLearner>* metric = nullptr;
  const DepthView* view = nullptr;
  const BrownianMotionSE3<S>* motion = nullptr;
  double scale_sigma = 0.0;     ///< σ of the log-scale step per frame (0: the scale is kept)
  bool cascade_base = false;    ///< also re-run the cascade's base stages after the Brownian step
  JointStart joint_start = JointStart::home;
  /// Optional mixture proposal (liex, beyond the paper): with probability `proposal_share` a particle
  /// starts from one of `proposals` (e.g. the current frame's full-estimate candidates), drawn by the
  /// cumulative weights `proposal_cdf`, instead of from its own previous state.
  std::span<const PoseCandidate<M>> proposals{};
  std::span<const double> proposal_cdf{};
  double proposal_share = 0.0;
  /// Optional head/tail check R_o (liex, beyond the paper): m becomes the expected error
  /// m + p·max(0, E_rev − m) of estimation (expected_error_mm), p = R_o's P(reversed).
  const HeadTailCheck<M, MetricLearner>* check = nullptr;

  /// Particles propagated together by propagate_block (their tree walks overlap).
  static constexpr int kBatch = learn::kQueryBatch;

  void propagate(const PoseParticle<M>& previous, PoseParticle<M>& out, Rng& rng) const {
    start(previous, out, rng);
    PoseParticle<M>* one = &out;
    finish(std::span<PoseParticle<M>* const>(&one, 1));
  }

  /// propagate() for several particles, with the same draws in the same order and the same results:
  /// first every particle's random step, then the cascade and the metric for all of them together.
  void propagate_block(std::span<const PoseParticle<M>* const> in, std::span<PoseParticle<M>* const> out,
                       Rng& rng) const {
    for (std::size_t i = 0; i < in.size(); ++i) start(*in[i], *out[i], rng);
    finish(out);
  }

 private:
  // The random part: proposal choice, the base's Brownian step, the scale step.
  void start(const PoseParticle<M>& previous, PoseParticle<M>& out, Rng& rng) const {
    const PoseCandidate<M>* from = &previous.pose;
    if (proposal_share > 0.0 && !proposals.empty()) {
      // Fixed draw order: two uniforms first (whether, and which candidate), always drawn.
      const double u = uniform01(rng), v = uniform01(rng) * proposal_cdf.back();
      if (u < proposal_share) from = &proposals[index_in_cdf(proposal_cdf, v)];
    }
    const PoseCandidate<M>& in = *from;
    out.pose.params = in.params;
    out.pose.scale = in.scale;
    // Fixed draw order per particle: 6 normals for ξ, then one for the scale.
    const SE3<S> g = motion->step(base_transform(*model, in.params), rng);
    const double z = standard_normal<double>(rng);
    if (joint_start == JointStart::home) reset_non_base_joints(*model, out.pose.params);
    set_base_transform(*model, out.pose.params, g);
    if (scale_sigma > 0.0) out.pose.scale = in.scale * static_cast<S>(std::exp(scale_sigma * z));
    out.pose.refresh_all(*model);
  }

  // The deterministic part: the cascade's stages (without the base's unless cascade_base), then m.
  void finish(std::span<PoseParticle<M>* const> out) const {
    PoseCandidate<M>* poses[kBatch];
    const PoseCandidate<M>* scored[kBatch];
    float errors[kBatch];
    pose_particles_detail::AnchorScratch<M, kBatch> anchors(*model);
    for (std::size_t first = 0; first < out.size(); first += kBatch) {
      const std::size_t n = std::min<std::size_t>(kBatch, out.size() - first);
      for (std::size_t i = 0; i < n; ++i) scored[i] = poses[i] = &out[first + i]->pose;
      cascade->apply_batch(*model, *view, std::span<PoseCandidate<M>* const>(poses, n), cascade_base);
      const std::span<const PoseCandidate<M>* const> batch(scored, n);
      metric->predict_batch(*model, *view, batch, anchors.data(), errors);
      if (check) {
        float reversed[kBatch];
        check->predict_batch(*model, *view, batch, anchors.data(), reversed);
        for (std::size_t i = 0; i < n; ++i) errors[i] = expected_error_mm(errors[i], reversed[i], check->reversed_error_mm());
      }
      for (std::size_t i = 0; i < n; ++i) out[first + i]->error_mm = errors[i];
    }
  }
};

/// (3) measure: log π = −m²/(2σ²); a NaN prediction makes the particle impossible.
template <KinematicModel M>
struct MetricLikelihood {
  double sigma_mm = 5.0;
  double log_likelihood(const PoseParticle<M>& p) const {
    const double m = static_cast<double>(p.error_mm);
    return -(m * m) / (2.0 * sigma_mm * sigma_mm);
  }
};

/// (4) estimate: group mean of the base, 3D mean of the joints (see the file comment).
template <KinematicModel M>
class PoseParticleEstimator {
 public:
  using S = typename M::Scalar;
  using Vector3 = typename M::Vector3;

  PoseParticleEstimator() = default;
  explicit PoseParticleEstimator(const M& model, MeanOptions mean = {.max_iterations = 50, .tolerance = 1e-10})
      : model_(&model), mean_options_(mean), positions_(make_joint_array<Vector3>(model, Vector3::Zero())) {}

  void prepare(std::size_t n) {
    bases_.resize(n);
    local_.resize(n);
  }

  /// > 0: estimate from the particles whose mean joint distance to the best particle is at most
  /// this (mm), their weights renormalised — the mean of the dominant mode when the particle set
  /// holds several hypotheses (e.g. a body seen both ways round), whose overall mean lies between
  /// them. 0: all particles (the paper's weighted average).
  void set_mode_radius(double mm) { mode_radius_mm_ = mm; }
  double mode_radius() const { return mode_radius_mm_; }

  void estimate(std::span<const PoseParticle<M>> particles, std::span<const double> all_weights, PoseParticle<M>& out) {
    const M& model = *model_;
    if (bases_.size() != particles.size()) bases_.resize(particles.size());
    best_ = 0;
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (all_weights[i] > all_weights[best_]) best_ = i;
    std::span<const double> weights = all_weights;
    if (mode_radius_mm_ > 0.0) {
      if (local_.size() != particles.size()) local_.resize(particles.size());
      const auto& b = particles[best_].pose;
      double total = 0.0;
      for (std::size_t i = 0; i < particles.size(); ++i) {
        double d = 0.0;
        for (int j = 0; j < model.num_joints(); ++j)
          d += static_cast<double>((particles[i].pose.position(j) - b.position(j)).norm());
        local_[i] = d <= mode_radius_mm_ * model.num_joints() ? all_weights[i] : 0.0;
        total += local_[i];
      }
      if (total > 0.0) {
        for (auto& w : local_) w /= total;
        weights = std::span<const double>(local_);
      }
    }
    for (std::size_t i = 0; i < particles.size(); ++i) bases_[i] = particles[i].pose.frames[0];
    mean_base_ = karcher_mean<SE3<S>>(std::span<const SE3<S>>(bases_), weights, mean_options_);
    for (auto& p : positions_) p.setZero();
    out.pose.params = particles[0].pose.params;
    out.pose.params.setZero();
    double log_scale = 0.0;
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const double w = weights[i];
      if (!(w > 0.0)) continue;
      const auto& c = particles[i].pose;
      for (int j = 0; j < model.num_joints(); ++j) positions_[static_cast<std::size_t>(j)] += static_cast<S>(w) * c.position(j);
      out.pose.params += static_cast<S>(w) * c.params;
      log_scale += w * std::log(static_cast<double>(c.scale));
    }
    set_base_transform(model, out.pose.params, mean_base_);
    out.pose.scale = static_cast<S>(std::exp(log_scale));
    if (out.pose.frames.size() != particles[0].pose.frames.size()) out.pose.frames = particles[0].pose.frames;
    out.pose.refresh_all(model);
    out.error_mm = std::numeric_limits<float>::quiet_NaN();  // scored by the tracker if wanted
  }

  /// The weighted Karcher mean of the particles' base transforms.
  const SE3<S>& mean_base() const { return mean_base_; }
  /// Σᵢ πᵢ pᵢⱼ for every joint j (camera frame, mm).
  const JointArray<M, Vector3>& mean_positions() const { return positions_; }
  /// The particle of largest weight (lowest predicted error); ties go to the lowest index.
  std::size_t best() const { return best_; }

 private:
  const M* model_ = nullptr;
  MeanOptions mean_options_;
  std::vector<SE3<S>> bases_;
  std::vector<double> local_;  ///< the dominant mode's renormalised weights (sized in prepare)
  double mode_radius_mm_ = 0.0;
  SE3<S> mean_base_;
  JointArray<M, Vector3> positions_{};
  std::size_t best_ = 0;
};

}  // namespace liex::tracking
