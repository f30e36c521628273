// The Lie-X tracker (paper §Tracking, Algorithm 3; SPEC §7): a particle filter over full articulated
// poses with K_r particles, built on the generic ParticleFilter and a trained PoseEstimator.
//
// Per frame: the object view is made once (foreground → crop, as in estimation); then
//   (1) select     — resample from the CDF of the weights (every frame, as Algorithm 3);
//   (2) propagate  — Brownian motion on SE(3) for the base, the cascade for the other joints
//                    (pose_particles.hpp: PoseParticleTransition);
//   (3) measure    — m = R_m's predicted error, π ∝ exp(−m²/2σ²), normalised;
//   (4) estimate   — weighted Karcher mean of the base, weighted mean of the 3D joint positions.
// The first frame initialises the particles from a full PoseEstimator estimate: around its K_t
// cascade outputs, each drawn with probability ∝ exp(−m²/2σ²) (`init_from_candidates`, default), or
// around the chosen estimate only; the base jittered by one Brownian step with every σ times
// `init_spread`, the scale log-normally. When the track is lost for
// `lost_frames` consecutive frames — the best particle's predicted error above
// `loss_threshold_mm`, or the mean skeleton's centroid farther than `lost_distance_factor` skeleton
// lengths from the object's start point — the frame is re-estimated from scratch and the particles
// re-initialised around that estimate.
//
// Output per frame (TrackFrame): the mean joint positions, the best particle's parameters and scale,
// the mean pose's base, R_m's predicted error of the mean pose (one extra metric evaluation on the
// pose made of the mean base, mean joint parameters and mean scale) and of the best particle, the
// ESS, and whether the frame (re-)initialised. On an initialising frame the outputs are the full
// estimate's.
//
// Determinism and allocation: all randomness comes from the filter's per-block streams and one
// stream for the full estimates, all seeded from `seed`; particles are scored in parallel when
// threads > 1, results are bit-identical for any thread count. Buffers are sized on the first
// frame; later frames (re-initialisations included) allocate nothing for compile-time skeletons.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/estimation/estimator.hpp"
#include "liex/tracking/particle_filter.hpp"
#include "liex/tracking/pose_particles.hpp"

namespace liex::tracking {

struct TrackerOptions {
  int particles = 200;  ///< K_r
  /// Per-frame σ of the base's Brownian increment, in the base joint's frame (twist order (ω, ν)):
  /// rotation (rad) about the base's x, y, z (z is the in-plane axis for top-view skeletons) and
  /// translation (mm) along them. C = diag(σ_ω², σ_ν²) unless `covariance` is non-zero.
  Eigen::Vector3d rotation_sigma_rad{0.03, 0.03, 0.10};
  Eigen::Vector3d translation_sigma_mm{2.5, 2.5, 1.0};
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  ///< full C; non-zero overrides the σ's
  double step = 1.0;         ///< δ of the Brownian motion per frame (the increment is √δ·ξ)
  double scale_sigma = 0.0;  ///< σ of the per-frame log-scale step (0: scale fixed per particle)
  double weight_sigma_mm = 3.0;  ///< σ of π ∝ exp(−m²/2σ²)
  ResamplingScheme resampling = ResamplingScheme::multinomial;
  int threads = 1;  ///< particle scoring threads (≤ 0: hardware concurrency)
  std::uint64_t seed = 0;
  /// Initial particles: the estimate's base moved by one Brownian step with C·init_spread², the
  /// scale multiplied by exp(N(0, init_scale_sigma²)).
  double init_spread = 1.0;
  double init_scale_sigma = 0.03;
  /// true: the initial particles are spread over all K_t cascade outputs of the full estimate, each
  /// drawn with probability ∝ exp(−m²/2σ²) of its predicted error m (several hypotheses, e.g. a body
  /// seen the wrong way round next to the right one, compete over the next frames); false: all
  /// particles around the chosen estimate only.
  bool init_from_candidates = true;
  double loss_threshold_mm = 20.0;   ///< best particle's predicted error above this → a lost frame
  double lost_distance_factor = 1.0; ///< mean centroid this many skeleton lengths off the start → lost (≤ 0: off)
  int lost_frames = 2;               ///< consecutive lost frames → re-initialise (≤ 0: never)
  bool cascade_base = false;         ///< also run the cascade's base stages (paper: Brownian only)
  /// Beyond the paper: every `check_every` frames (0 = never) a full pose estimate is made beside the
  /// track; when the learned metric predicts it better than the track's mean pose by more than
  /// `check_margin_mm` on `lost_frames` consecutive checks, the track is lost (e.g. it has turned
  /// round or slid off the body while its own predicted error stayed low) and re-initialises from
  /// that estimate.
  int check_every = 0;
  double check_margin_mm = 2.0;
  /// Beyond the paper (a detector-driven mixture proposal, as in boosted particle filters): this share
  /// of the particles is proposed each frame around the candidates of a full estimate of that frame
  /// (drawn ∝ exp(−m²/2σ²) of their predicted errors), the rest by the Brownian step from their own
  /// state. 0 = the paper's proposal. A full estimate is then made every frame (it also serves the
  /// checks above).
  double proposal_share = 0.1;
  /// K_t of those per-frame full estimates: at most the estimator's own K_t (0 = that K_t). They
  /// seed only `proposal_share` of the particles; with the standard mouse model 20 of its 40 tracked
  /// as well as all 40 at 9 % less time per frame (docs/tracking.md).
  int proposal_candidates = 20;
  /// > 0: the estimate is the weighted mean of the particles within this mean joint distance (mm) of
  /// the best one (the dominant hypothesis); 0: of all particles (the paper's weighted average).
  double mode_radius_mm = 0.0;
  JointStart joint_start = JointStart::home;
  /// Beyond the paper: when the estimator holds a head/tail check R_o (and uses it), the particles'
  /// m is R_m's prediction raised by R_o's P(reversed) exactly as in estimation (head_tail_check.hpp),
  /// so a particle on a body seen the wrong way round weighs as little as such a candidate ranks.
  /// Off: on the mouse validation track it did not help (docs/tracking.md, session 18).
  bool head_tail_check = false;
  std::size_t block_size = 16;       ///< particles per random stream (part of the stream layout)
};

/// The tracker's output for one frame.
template <KinematicModel M>
struct TrackFrame {
  using S = typename M::Scalar;
  JointArray<M, typename M::Vector3> positions{};  ///< Σᵢ πᵢ p_ij (camera frame, mm)
  typename M::Params params;  ///< the best particle's parameters
  S scale = 1;                ///< the best particle's scale
  SE3<S> base;                ///< weighted Karcher mean of the particles' base transforms
  float predicted_error_mm = 0;  ///< R_m on the mean pose (the full estimate's on initialising frames)
  float best_error_mm = 0;       ///< R_m of the best particle
  double ess = 0;                ///< effective sample size after measuring
  bool initialised = false;      ///< this frame (re-)initialised the particles from a full estimate
  bool lost = false;             ///< this frame counted as lost
  long frame = -1;               ///< 0-based frame index since construction / reset()
};

template <KinematicModel M, class CascadeLearner, class MetricLearner>
class LieXTracker {
 public:
  using S = typename M::Scalar;
  using Vector3 = typename M::Vector3;
  using Estimator = PoseEstimator<M, CascadeLearner, MetricLearner>;
  using Particle = PoseParticle<M>;
  using Filter = ParticleFilter<Particle, PoseParticleEstimator<M>>;

  /// `estimator` must outlive the tracker. Throws std::invalid_argument for invalid options.
  explicit LieXTracker(const Estimator& estimator, TrackerOptions options = {})
      : estimator_(&estimator), options_(validated(options)), model_(estimator.model()),
        motion_(covariance(options_), options_.step),
        init_motion_(covariance(options_) * (options_.init_spread * options_.init_spread), options_.step),
        filter_(std::make_unique<Filter>(static_cast<std::size_t>(options_.particles), filter_options(options_),
                                         make_estimator(model_, options_))) {
    view_options_ = estimator.options().view;
    view_options_.foreground.compute_cloud = false;  // the view needs the mask and statistics only
    out_.positions = make_joint_array<Vector3>(model_, Vector3::Zero());
    out_.params = zero_params(model_);
    anchors_ = make_joint_array<FeatureAnchor>(model_);
    for (int j = 1; j < model_.num_joints(); ++j) length_ += static_cast<double>(model_.offset(j).norm());
    reset(options_.seed);
  }

  /// Forgets the track: the next frame initialises; all streams re-seeded from `seed`.
  void reset(std::uint64_t seed) {
    options_.seed = seed;
    filter_->reset(seed);
    estimate_rng_ = make_stream(seed, kEstimateStream);
    lost_count_ = 0;
    check_count_ = 0;
    frame_ = 0;
    reinitialisations_ = 0;
  }
  void reset() { reset(options_.seed); }

  /// Tracks one depth frame. Throws NoForegroundError for a frame without an object (the track is
  /// kept; the next frame continues from it).
  template <class CameraScalar>
  const TrackFrame<M>& track(const DepthImage& depth, const PinholeCamera<CameraScalar>& camera) {
    if (frame_ == 0) reserve_view(depth);
    // A copy without the name: the view's camera is a cast of this one, and copying a long name
    // would allocate on every frame.
    const PinholeCamera<CameraScalar> nameless{camera.fx, camera.fy, camera.cx, camera.cy, camera.width, camera.height, {}};
    Eigen::Vector3d start;
    const DepthView view = make_object_view(depth, nameless, view_options_, view_ws_, start);
    return track_view(view, start.cast<S>());
  }

  /// The same on an already extracted object view and start point (camera frame, mm).
  const TrackFrame<M>& track_view(const DepthView& view, const Vector3& start) {
    out_.lost = false;
    if (!filter_->initialized()) {
      initialise(view, start);
      out_.frame = frame_++;
      return out_;
    }
    const bool check = options_.check_every > 0 && frame_ % options_.check_every == 0;
    const bool propose = options_.proposal_share > 0.0;
    if (check || propose) {
      check_ = estimator_->estimate_view(view, start, estimate_rng_, check_ws_, check_candidates());
      if (propose) candidate_cdf(check_ws_, check_.predicted_error_mm, proposal_cdf_);
    }
    PoseParticleTransition<M, CascadeLearner, MetricLearner> transition{
        &model_, &estimator_->cascade(), &estimator_->metric(), &view, &motion_,
        options_.scale_sigma, options_.cascade_base, options_.joint_start};
    if (options_.head_tail_check && estimator_->options().head_tail_check && estimator_->head_tail_check())
      transition.check = &*estimator_->head_tail_check();
    if (propose) {
      transition.proposals = std::span<const PoseCandidate<M>>(check_ws_.candidates);
      transition.proposal_cdf = std::span<const double>(proposal_cdf_);
      transition.proposal_share = options_.proposal_share;
    }
    const StepReport& report = filter_->step(transition, MetricLikelihood<M>{options_.weight_sigma_mm});
    const auto& est = filter_->estimator();
    const Particle& best = filter_->particles()[est.best()];
    const Particle& mean = filter_->estimate();
    for (int j = 0; j < model_.num_joints(); ++j)
      out_.positions[static_cast<std::size_t>(j)] = est.mean_positions()[static_cast<std::size_t>(j)];
    out_.params = best.pose.params;
    out_.scale = best.pose.scale;
    out_.base = est.mean_base();
    out_.best_error_mm = best.error_mm;
    out_.predicted_error_mm = estimator_->metric().predict(model_, view, mean.pose, anchors_.data());
    out_.ess = report.ess;
    out_.initialised = false;

    out_.lost = is_lost(start);
    lost_count_ = out_.lost ? lost_count_ + 1 : 0;
    bool rescue = false;
    if (check) {
      const bool better = static_cast<double>(check_.predicted_error_mm) + options_.check_margin_mm <
                          static_cast<double>(out_.predicted_error_mm);
      check_count_ = better ? check_count_ + 1 : 0;
      rescue = better && check_count_ >= std::max(1, options_.lost_frames);
    }
    if (rescue) {
      // Re-initialise from the check's estimate (its candidates become the initial hypotheses).
      std::swap(full_, check_);
      std::swap(estimator_ws_, check_ws_);
      seed_from_full();
      out_.lost = true;
      ++reinitialisations_;
    } else if (options_.lost_frames > 0 && lost_count_ >= options_.lost_frames) {
      initialise(view, start);
      out_.lost = true;
      ++reinitialisations_;
    }
    out_.frame = frame_++;
    return out_;
  }

  const TrackFrame<M>& last() const { return out_; }
  /// Re-initialisations after lost tracks since construction / reset() (the first frame's
  /// initialisation not counted).
  int reinitialisations() const { return reinitialisations_; }
  long frames() const { return frame_; }
  const TrackerOptions& options() const { return options_; }
  const Filter& filter() const { return *filter_; }
  const M& model() const { return model_; }
  /// The full estimate of the last initialising frame.
  const EstimateResult<M>& last_full_estimate() const { return full_; }

 private:
  static constexpr std::uint64_t kEstimateStream = 0x5eed5eedULL << 20;

  static TrackerOptions validated(const TrackerOptions& o) {
    auto bad = [](const std::string& what) { throw std::invalid_argument("LieXTracker: " + what); };
    if (o.particles < 1) bad("particles (K_r) must be >= 1, got " + std::to_string(o.particles));
    if (!(o.step > 0.0)) bad("Brownian step must be > 0");
    if (!(o.weight_sigma_mm > 0.0)) bad("weight_sigma_mm (sigma of pi) must be > 0");
    if (!(o.scale_sigma >= 0.0) || !(o.init_scale_sigma >= 0.0) || !(o.init_spread >= 0.0))
      bad("scale_sigma, init_scale_sigma and init_spread must be >= 0");
    if (!(o.rotation_sigma_rad.minCoeff() >= 0.0) || !(o.translation_sigma_mm.minCoeff() >= 0.0))
      bad("Brownian sigmas must be >= 0");
    if (std::isnan(o.loss_threshold_mm) || std::isnan(o.lost_distance_factor)) bad("loss settings must not be NaN");
    if (!(o.mode_radius_mm >= 0.0)) bad("mode_radius_mm must be >= 0");
    if (o.check_every < 0 || std::isnan(o.check_margin_mm)) bad("check_every must be >= 0 and check_margin_mm a number");
    if (!(o.proposal_share >= 0.0 && o.proposal_share <= 1.0)) bad("proposal_share must be in [0, 1]");
    if (o.proposal_candidates < 0) bad("proposal_candidates must be >= 0");
    if (o.block_size == 0) bad("block_size must be > 0");
    return o;
  }
  static Eigen::Matrix<double, 6, 6> covariance(const TrackerOptions& o) {
    if (!o.covariance.isZero(0.0)) return o.covariance;
    Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 3; ++k) {
      c(k, k) = o.rotation_sigma_rad(k) * o.rotation_sigma_rad(k);
      c(3 + k, 3 + k) = o.translation_sigma_mm(k) * o.translation_sigma_mm(k);
    }
    return c;
  }
  static PoseParticleEstimator<M> make_estimator(const M& model, const TrackerOptions& o) {
    PoseParticleEstimator<M> e(model);
    e.set_mode_radius(o.mode_radius_mm);
    return e;
  }
  static ParticleFilterOptions filter_options(const TrackerOptions& o) {
    ParticleFilterOptions f;
    f.resampling = o.resampling;
    f.ess_threshold = 1.0;  // Algorithm 3 resamples every frame
    f.seed = o.seed;
    f.threads = o.threads;
    f.block_size = o.block_size;
    f.on_all_impossible = AllImpossiblePolicy::reset_to_uniform;
    return f;
  }

  // Sizes the view's buffers for the largest crop of this camera, so later frames never grow them.
  void reserve_view(const DepthImage& depth) {
    view_ws_.crop.pixels().reserve(depth.size());
    auto& components = view_ws_.foreground.work.components;
    components.sizes.reserve(depth.size() / 4 + 16);
    components.runs.reserve(depth.size() / 4 + 16);
    components.run_labels.reserve(depth.size() / 4 + 16);
  }

  bool is_lost(const Vector3& start) const {
    if (static_cast<double>(out_.best_error_mm) > options_.loss_threshold_mm) return true;
    if (!(options_.lost_distance_factor > 0.0)) return false;
    Vector3 centroid = Vector3::Zero();
    for (const auto& p : out_.positions) centroid += p;
    centroid /= static_cast<S>(model_.num_joints());
    const double scale = static_cast<double>(filter_->estimate().pose.scale);
    return static_cast<double>((centroid - start).norm()) > options_.lost_distance_factor * length_ * scale;
  }

  void initialise(const DepthView& view, const Vector3& start) {
    full_ = estimator_->estimate_view(view, start, estimate_rng_, estimator_ws_);
    if ((options_.check_every > 0 || options_.proposal_share > 0.0) && check_ws_.candidates.empty()) {
      check_ws_ = estimator_ws_;  // sized once, so the checks never allocate
      check_ = full_;
      // Both workspaces swap on a rescue, so both hold the larger of the two candidate counts.
      const auto most = static_cast<std::size_t>(std::max(check_candidates(), estimator_->options().candidates));
      for (auto* ws : {&check_ws_, &estimator_ws_}) {
        ws->candidates.reserve(most);
        ws->scores.reserve(most);
        ws->visited.reserve(most);
        ws->pointers.reserve(most);
        ws->anchors.reserve(most * static_cast<std::size_t>(model_.num_joints()));
      }
      proposal_cdf_.reserve(most);
    }
    seed_from_full();
  }

  int check_candidates() const {
    const int own = estimator_->options().candidates;
    return options_.proposal_candidates > 0 ? std::min(options_.proposal_candidates, own) : own;
  }

  // CDF of π(m) over a full estimate's candidates (relative to the chosen one's m0, so that it never
  // underflows to 0). `cdf` keeps its capacity.
  void candidate_cdf(const EstimatorWorkspace<M>& ws, float chosen, std::vector<double>& cdf) const {
    cdf.resize(ws.candidates.size());
    double total = 0;
    const double m0 = static_cast<double>(chosen), two_s2 = 2.0 * options_.weight_sigma_mm * options_.weight_sigma_mm;
    for (std::size_t k = 0; k < ws.candidates.size(); ++k) {
      const double m = static_cast<double>(ws.scores[k]);
      const double w = std::exp(-(m * m - m0 * m0) / two_s2);
      total += std::isfinite(w) ? w : 0.0;
      cdf[k] = total;
    }
  }

  // Initialises the particles from full_ and its candidates (estimator_ws_).
  void seed_from_full() {
    seed_pose_ = PoseCandidate<M>(model_, full_.params, full_.scale);
    const float predicted = full_.predicted_error_mm;
    const auto& candidates = estimator_ws_.candidates;
    const bool multi = options_.init_from_candidates && candidates.size() > 1;
    if (multi) candidate_cdf(estimator_ws_, predicted, init_cdf_);
    filter_->initialize([&](Particle& out, Rng& rng) {
      const PoseCandidate<M>* from = &seed_pose_;
      if (multi) {
        from = &candidates[index_in_cdf(init_cdf_, uniform01(rng) * init_cdf_.back())];
      }
      out.pose = *from;
      const SE3<S> g = init_motion_.step(base_transform(model_, from->params), rng);
      set_base_transform(model_, out.pose.params, g);
      out.pose.scale = from->scale * static_cast<S>(std::exp(options_.init_scale_sigma * standard_normal<double>(rng)));
      out.pose.refresh_all(model_);
      out.error_mm = predicted;
    });
    for (int j = 0; j < model_.num_joints(); ++j)
      out_.positions[static_cast<std::size_t>(j)] = full_.positions[static_cast<std::size_t>(j)];
    out_.params = full_.params;
    out_.scale = full_.scale;
    out_.base = base_transform(model_, full_.params);
    out_.predicted_error_mm = out_.best_error_mm = predicted;
    out_.ess = filter_->effective_sample_size();
    out_.initialised = true;
    lost_count_ = 0;
    check_count_ = 0;
  }

  const Estimator* estimator_;
  TrackerOptions options_;
  const M& model_;  ///< the estimator's (which outlives the tracker)
  BrownianMotionSE3<S> motion_, init_motion_;
  std::unique_ptr<Filter> filter_;
  ObjectViewOptions view_options_;
  ObjectViewWorkspace view_ws_;
  EstimatorWorkspace<M> estimator_ws_, check_ws_;
  EstimateResult<M> full_, check_;
  PoseCandidate<M> seed_pose_;
  std::vector<double> init_cdf_;  ///< over the full estimate's candidates (sized once)
  std::vector<double> proposal_cdf_;  ///< over the check estimate's candidates (proposal_share > 0)
  JointArray<M, FeatureAnchor> anchors_{};
  Rng estimate_rng_;
  TrackFrame<M> out_;
  double length_ = 0.0;  ///< Σ bone lengths at scale 1 (mm)
  int lost_count_ = 0;
  int check_count_ = 0;
  int reinitialisations_ = 0;
  long frame_ = 0;
};

}  // namespace liex::tracking
