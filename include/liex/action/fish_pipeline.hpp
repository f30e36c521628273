// The full-pipeline mode of the synthetic fish actions (docs/actions.md §10): every frame of a
// ground-truth fish track is rendered with the fish capture set-up (camera, tank bottom, light-field
// sensor model, fish body) and the pose is estimated from the depth image by a trained fish Lie-X
// estimator (per frame) or followed by the Lie-X tracker, so the action classifier sees estimated
// poses instead of the truth plus a noise model.
//
//   make_fish_pipeline_estimate(estimator, options, log)   the FishActionOptions::estimate hook
//   load_fish_estimator(path)                              a saved fish estimator, with clear errors
//   fish_track_error(truth, estimate)                      mean per-frame joint error (mm)
//   fish_outside_scale_range(lo, hi)                       fish whose size the candidates cannot take
//   summarise_fish_tracks(set, log)                        errors per split / class, scales per fish
//
// Coordinates. The action generator works in the tank frame (camera at the origin, z toward the
// camera, the fish at z ≈ −400…−430 mm); liex cameras look along +z with y down. The two differ by
// the rotation by π about x (as the BII tracks, render/sequence_source.hpp), which the hook applies
// to the base before rendering and undoes on the estimate; the joint angles are frame-independent.
//
// Frames. Frame f of a sequence with hook seed s renders with make_stream(s, f) and draws its initial
// poses from make_stream(mix_seed(s ^ K), f) (the tracker is seeded from s), so a sequence's result
// depends on its seed only, never on the thread running it or on the other sequences: with
// generate_fish_actions' per-sequence seeds the whole set is identical for any thread count.
// Renderers (their background noise bank is fixed by RenderOptions::bank_seed, their output by the
// Rng alone) are pooled and reused across sequences.
//
// Failures are kept visible: a frame without foreground (the fish swam out of the view) or with a
// non-finite estimate holds the previous frame's estimate (frames before the first estimate take
// the first one); every sequence's counts go into a FishPipelineLog. A sequence with no estimate at
// all throws ActionSequenceError. The estimated scale is the chosen candidate's: the cascade does not
// refine it, so it stays within the initial poses' range (InitialPoseOptions: U[0.9, 1.1] × the
// model's scale by default — fish_outside_scale_range names the generated fish outside it — or,
// with an area calibration as in the fish presets, ŝ·U[0.95, 1.05] around each frame's estimate).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/action/action_error.hpp"
#include "liex/action/fish_actions.hpp"
#include "liex/estimation/estimator.hpp"
#include "liex/estimation/serialize.hpp"
#include "liex/kinematics/forward_kinematics.hpp"
#include "liex/learn/random_forest.hpp"
#include "liex/render/setups.hpp"
#include "liex/tracking/lie_x_tracker.hpp"

namespace liex {

static_assert(FishTank{}.bottom_z == -render::setups::fish_tank_bottom_mm,
              "the action generator's tank bottom must be the rendered one");

enum class FishPipelineMode {
  estimate,  ///< every frame estimated from scratch (K_t candidates, learned metric)
  track,     ///< the Lie-X tracker (Algorithm 3) over the sequence, re-initialising when lost
};

inline FishPipelineMode parse_fish_pipeline_mode(const std::string& s) {
  if (s == "estimate") return FishPipelineMode::estimate;
  if (s == "track") return FishPipelineMode::track;
  throw std::invalid_argument("fish pipeline mode '" + s + "': expected estimate or track");
}
inline const char* fish_pipeline_mode_name(FishPipelineMode m) {
  return m == FishPipelineMode::estimate ? "estimate" : "track";
}

/// What one sequence went through.
struct FishPipelineSequence {
  std::uint64_t seed = 0;
  int frames = 0;
  int not_visible = 0;        ///< frames without foreground: the estimate was held
  int failed = 0;             ///< frames with a non-finite estimate: the estimate was held
  int reinitialisations = 0;  ///< track mode: re-initialisations after lost tracks
  double render_seconds = 0, estimate_seconds = 0;  ///< thread time
  std::vector<std::uint8_t> held_frames;  ///< per frame: 1 = the pose is a held one
  int held() const { return not_visible + failed; }
};

/// Sums over the sequences seen so far.
struct FishPipelineTotals {
  int sequences = 0, frames = 0, not_visible = 0, failed = 0, reinitialisations = 0;
  int sequences_with_held_frames = 0;
  double render_seconds = 0, estimate_seconds = 0;
  int held() const { return not_visible + failed; }
};

/// Thread-safe record of the hook's sequences, keyed by their seed (FishActionSet::estimate_seeds).
class FishPipelineLog {
 public:
  /// Adds a sequence's record and returns the totals including it.
  FishPipelineTotals add(const FishPipelineSequence& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    by_seed_[s.seed] = s;
    totals_.sequences += 1;
    totals_.frames += s.frames;
    totals_.not_visible += s.not_visible;
    totals_.failed += s.failed;
    totals_.reinitialisations += s.reinitialisations;
    totals_.sequences_with_held_frames += s.held() > 0 ? 1 : 0;
    totals_.render_seconds += s.render_seconds;
    totals_.estimate_seconds += s.estimate_seconds;
    return totals_;
  }
  FishPipelineTotals totals() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return totals_;
  }
  std::optional<FishPipelineSequence> find(std::uint64_t seed) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = by_seed_.find(seed);
    if (it == by_seed_.end()) return std::nullopt;
    return it->second;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    by_seed_.clear();
    totals_ = {};
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::uint64_t, FishPipelineSequence> by_seed_;
  FishPipelineTotals totals_;
};

struct FishPipelineOptions {
  FishPipelineMode mode = FishPipelineMode::estimate;
  int candidates = 0;  ///< K_t at test time (0: the estimator's own)
  /// Foreground extraction of the rendered frames (used instead of the estimator's saved view
  /// options): the fish preset's depth cut (everything nearer than 0.3 mm above the tank bottom),
  /// and at least 200 pixels in the largest component. A whole fish covers ≈ 2300–3200 pixels at
  /// 400–430 mm; with no fish in view the sensor noise alone leaves blobs of ≈ 10–20 pixels, which
  /// would otherwise be "estimated".
  ObjectViewOptions view = [] {
    ObjectViewOptions v;
    v.foreground.far = static_cast<float>(render::setups::fish_tank_bottom_mm - 0.3);
    v.foreground.min_pixels = 200;
    v.foreground.compute_cloud = false;  // the view needs the mask and statistics only
    return v;
  }();
  tracking::TrackerOptions tracker;  ///< track mode; its seed and threads are set per sequence
  render::RenderSetup setup = render::setups::fish();
  render::RenderOptions render;
  /// Called after every sequence with the running totals (serialised; from the worker threads).
  std::function<void(const FishPipelineTotals&)> progress;
};

using FishEstimateHook = decltype(FishActionOptions::estimate);

/// The tank frame of the action generator ↔ the liex camera frame (an involution).
inline SE3d fish_tank_to_camera() { return SE3d(SO3d::rot_x(std::numbers::pi), Eigen::Vector3d::Zero()); }

/// Mean over frames of the mean joint distance (mm) between two tracks of the same length.
struct FishTrackError {
  double sum_mm = 0;  ///< Σ over frames of the frame's mean joint distance
  int frames = 0;
  double mean_mm() const { return frames > 0 ? sum_mm / frames : 0.0; }
  void add(const FishTrackError& o) {
    sum_mm += o.sum_mm;
    frames += o.frames;
  }
};
/// Frames with skip[f] != 0 are left out (skip empty: none).
inline FishTrackError fish_track_error(const PoseTrack<FishSkeleton>& truth, const PoseTrack<FishSkeleton>& estimate,
                                       const FishSkeleton& model = FishSkeleton(),
                                       const std::vector<std::uint8_t>& skip = {}) {
  if (truth.size() != estimate.size() || (!skip.empty() && skip.size() != truth.params.size()))
    throw std::invalid_argument("fish_track_error: " + std::to_string(truth.size()) + " true frames, " +
                                std::to_string(estimate.size()) + " estimated, " + std::to_string(skip.size()) +
                                " skip flags");
  auto a = make_joint_array<SE3d>(model), b = a;
  FishTrackError e;
  for (int f = 0; f < truth.size(); ++f) {
    const auto k = static_cast<std::size_t>(f);
    if (!skip.empty() && skip[k]) continue;
    forward_kinematics(model.with_scale(truth.scales[k]), truth.params[k], std::span<SE3d>(a));
    forward_kinematics(model.with_scale(estimate.scales[k]), estimate.params[k], std::span<SE3d>(b));
    double sum = 0;
    for (std::size_t j = 0; j < a.size(); ++j) sum += (a[j].translation() - b[j].translation()).norm();
    e.sum_mm += sum / static_cast<double>(a.size());
    ++e.frames;
  }
  return e;
}

/// The fish of fish_individuals() whose skeleton scale lies outside [scale_min, scale_max] (the
/// estimator's initial-pose scale range times its model's scale).
inline std::vector<FishIndividual> fish_outside_scale_range(double scale_min, double scale_max) {
  std::vector<FishIndividual> out;
  for (const auto& f : fish_individuals())
    if (f.scale < scale_min - 1e-12 || f.scale > scale_max + 1e-12) out.push_back(f);
  return out;
}

/// Pose errors of a generated set's tracks against its truth (summed in sequence order, so the
/// numbers are the same for any thread count) and the estimated scale of each fish. With the
/// pipeline's log also the errors over the frames that were estimated (not held) and the held
/// frames per class.
struct FishPipelineSummary {
  FishTrackError all, train, test;
  std::array<FishTrackError, fish_action_count> by_class{};
  FishTrackError estimated;  ///< the frames with their own estimate (needs the log)
  std::array<int, fish_action_count> held_by_class{};
  struct FishScale {
    int fish = 0;
    double true_scale = 1, mean_estimated = 0, min_estimated = 0, max_estimated = 0;
    int frames = 0;
  };
  std::vector<FishScale> by_fish;  ///< the fish that occur in the set, in id order
};
inline FishPipelineSummary summarise_fish_tracks(const FishActionSet& set, const FishPipelineLog* log = nullptr) {
  FishPipelineSummary s;
  const auto fishes = fish_individuals();
  const FishSkeleton model;
  std::vector<FishPipelineSummary::FishScale> scale(fishes.size());
  for (std::size_t i = 0; i < set.tracks.size(); ++i) {
    const FishTrackError e = fish_track_error(set.truth[i], set.tracks[i], model);
    s.all.add(e);
    (static_cast<int>(i) < set.n_train ? s.train : s.test).add(e);
    s.by_class[static_cast<std::size_t>(set.actions[i])].add(e);
    if (log && i < set.estimate_seeds.size()) {
      const auto rec = log->find(set.estimate_seeds[i]);
      if (!rec) throw std::invalid_argument("summarise_fish_tracks: sequence " + set.samples[i].id + " is not in the log");
      s.estimated.add(fish_track_error(set.truth[i], set.tracks[i], model, rec->held_frames));
      s.held_by_class[static_cast<std::size_t>(set.actions[i])] += rec->held();
    }
    const int id = std::stoi(set.samples[i].subject);
    auto& f = scale[static_cast<std::size_t>(id - 1)];
    for (double x : set.tracks[i].scales) {
      f.min_estimated = f.frames == 0 ? x : std::min(f.min_estimated, x);
      f.max_estimated = f.frames == 0 ? x : std::max(f.max_estimated, x);
      f.mean_estimated += x;
      ++f.frames;
    }
  }
  for (std::size_t k = 0; k < scale.size(); ++k) {
    if (scale[k].frames == 0) continue;
    scale[k].fish = fishes[k].id;
    scale[k].true_scale = fishes[k].scale;
    scale[k].mean_estimated /= scale[k].frames;
    s.by_fish.push_back(scale[k]);
  }
  return s;
}

using FishForest = learn::RandomForestRegressor<PoseIndexedFeature>;
using FishEstimator = PoseEstimator<FishSkeleton, FishForest, FishForest>;

/// Loads a fish estimator (e.g. `liex-fish --out DIR` → DIR/model.liexmodel). Throws
/// std::runtime_error naming the file when it cannot be read, holds no estimator, or was trained
/// for another skeleton.
template <class L1 = FishForest, class L2 = FishForest>
PoseEstimator<FishSkeleton, L1, L2> load_fish_estimator(const std::filesystem::path& path) {
  const ModelFileInfo info = inspect_model_file(path);
  if (info.kind != kEstimatorModelKind)
    throw std::runtime_error("model file '" + path.string() + "': holds a '" + info.kind +
                             "' model; the fish pipeline needs a fish 'estimator' (liex-fish --out DIR writes "
                             "DIR/model.liexmodel)");
  if (info.skeleton_name != "fish")
    throw std::runtime_error("model file '" + path.string() + "': the estimator was trained for skeleton '" +
                             info.skeleton_name + "', the fish pipeline needs a fish estimator");
  return load_estimator<FishSkeleton, L1, L2>(path, FishSkeleton{});
}

namespace fish_pipeline_detail {

inline constexpr std::uint64_t kInitialPoseStream = 0x1417'1a15ULL;
inline constexpr std::uint64_t kTrackerStream = 0x7ac4'e7ULL;

template <class L1, class L2>
class State {
 public:
  using Estimator = PoseEstimator<FishSkeleton, L1, L2>;

  State(Estimator estimator, FishPipelineOptions options, std::shared_ptr<FishPipelineLog> log)
      : estimator_(std::move(estimator)), options_(std::move(options)), log_(std::move(log)) {
    EstimatorOptions eo = estimator_.options();
    eo.threads = 1;  // the hook runs on generate_fish_actions' threads, one sequence each
    if (options_.candidates > 0) eo.candidates = options_.candidates;
    eo.view = options_.view;
    estimator_.set_options(eo);
    if (options_.mode == FishPipelineMode::track)  // invalid tracker options throw here, not per sequence
      (void)tracking::LieXTracker<FishSkeleton, L1, L2>(estimator_, tracker_options(0));
  }

  PoseTrack<FishSkeleton> run(const PoseTrack<FishSkeleton>& truth, std::uint64_t seed) {
    using clock = std::chrono::steady_clock;
    const FishSkeleton& model = estimator_.model();
    validate_track(model, truth);
    const int n = truth.size();
    FishPipelineSequence rec;
    rec.seed = seed;
    rec.frames = n;
    rec.held_frames.assign(static_cast<std::size_t>(n), 0);
    PoseTrack<FishSkeleton> out;
    out.resize(model, n);
    out.times = truth.times;
    std::vector<char> have(static_cast<std::size_t>(n), 0);

    RendererLease lease(*this);
    auto frames = make_joint_array<SE3d>(model);
    DepthImage depth;
    ObjectViewWorkspace view_ws;
    EstimatorWorkspace<FishSkeleton> ws;
    std::optional<tracking::LieXTracker<FishSkeleton, L1, L2>> tracker;
    if (options_.mode == FishPipelineMode::track) tracker.emplace(estimator_, tracker_options(seed));
    const SE3d to_camera = fish_tank_to_camera();
    for (int f = 0; f < n; ++f) {
      const auto k = static_cast<std::size_t>(f);
      auto t0 = clock::now();
      forward_kinematics(model.with_scale(truth.scales[k]), truth.params[k], std::span<SE3d>(frames));
      for (auto& g : frames) g = to_camera * g;
      Rng render_rng = make_stream(seed, k);
      lease.renderer().render(std::span<const SE3d>(frames), render_rng, depth);
      auto t1 = clock::now();
      rec.render_seconds += std::chrono::duration<double>(t1 - t0).count();
      typename FishSkeleton::Params params;
      double scale = 0;
      try {
        Eigen::Vector3d start;
        const DepthView view = make_object_view(depth, options_.setup.camera, options_.view, view_ws, start);
        if (tracker) {
          const auto& r = tracker->track_view(view, start);
          params = r.params;
          scale = static_cast<double>(r.scale);
        } else {
          Rng rng = make_stream(mix_seed(seed ^ kInitialPoseStream), k);
          const auto r = estimator_.estimate_view(view, start, rng, ws);
          params = r.params;
          scale = static_cast<double>(r.scale);
        }
      } catch (const NoForegroundError&) {
        ++rec.not_visible;
        rec.estimate_seconds += std::chrono::duration<double>(clock::now() - t1).count();
        continue;
      }
      rec.estimate_seconds += std::chrono::duration<double>(clock::now() - t1).count();
      if (!params.allFinite() || !std::isfinite(scale) || !(scale > 0)) {
        ++rec.failed;
        continue;
      }
      set_base_transform(model, params, to_camera * base_transform(model, params));
      out.params[k] = params;
      out.scales[k] = scale;
      have[k] = 1;
    }
    if (tracker) rec.reinitialisations = tracker->reinitialisations();
    // Hold: frames without an estimate take the previous one, leading ones the first.
    int first = -1;
    for (int f = 0; f < n && first < 0; ++f)
      if (have[static_cast<std::size_t>(f)]) first = f;
    if (first < 0)
      throw ActionSequenceError("fish pipeline (sequence seed " + std::to_string(seed) + ", " + std::to_string(n) +
                                " frames): no frame gave an estimate (" + std::to_string(rec.not_visible) +
                                " without the fish in view, " + std::to_string(rec.failed) + " non-finite)");
    for (int f = 0; f < n; ++f) {
      const auto k = static_cast<std::size_t>(f);
      if (have[k]) continue;
      rec.held_frames[k] = 1;
      const auto from = static_cast<std::size_t>(f < first ? first : f - 1);
      out.params[k] = out.params[from];
      out.scales[k] = out.scales[from];
    }
    if (log_) {
      const FishPipelineTotals totals = log_->add(rec);
      if (options_.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex_);
        options_.progress(totals);
      }
    }
    return out;
  }

 private:
  tracking::TrackerOptions tracker_options(std::uint64_t seed) const {
    tracking::TrackerOptions to = options_.tracker;
    to.seed = mix_seed(seed ^ kTrackerStream);
    to.threads = 1;
    return to;
  }

  // A renderer from the pool for one sequence (created on first need; results never depend on
  // which renderer a sequence gets).
  class RendererLease {
   public:
    explicit RendererLease(State& s) : s_(s) {
      std::lock_guard<std::mutex> lock(s_.pool_mutex_);
      if (!s_.idle_.empty()) {
        r_ = std::move(s_.idle_.back());
        s_.idle_.pop_back();
      }
    }
    RendererLease(const RendererLease&) = delete;
    RendererLease& operator=(const RendererLease&) = delete;
    ~RendererLease() {
      if (!r_) return;
      std::lock_guard<std::mutex> lock(s_.pool_mutex_);
      s_.idle_.push_back(std::move(r_));
    }
    render::DepthRenderer& renderer() {
      if (!r_) r_ = std::make_unique<render::DepthRenderer>(render::make_renderer(s_.options_.setup, s_.options_.render));
      return *r_;
    }

   private:
    State& s_;
    std::unique_ptr<render::DepthRenderer> r_;
  };

  Estimator estimator_;
  FishPipelineOptions options_;
  std::shared_ptr<FishPipelineLog> log_;
  std::mutex pool_mutex_, progress_mutex_;
  std::vector<std::unique_ptr<render::DepthRenderer>> idle_;
};

}  // namespace fish_pipeline_detail

/// The FishActionOptions::estimate hook of the full pipeline: renders every frame of the truth and
/// estimates (or tracks) it with `estimator` (see the header comment). The hook may be called from
/// several threads at once; `log` (optional) receives every sequence's record.
template <class L1, class L2>
FishEstimateHook make_fish_pipeline_estimate(PoseEstimator<FishSkeleton, L1, L2> estimator,
                                             FishPipelineOptions options = {},
                                             std::shared_ptr<FishPipelineLog> log = nullptr) {
  if (options.candidates < 0) throw std::invalid_argument("fish pipeline: candidates must be >= 0");
  if (!log && options.progress) log = std::make_shared<FishPipelineLog>();
  auto state = std::make_shared<fish_pipeline_detail::State<L1, L2>>(std::move(estimator), std::move(options),
                                                                      std::move(log));
  return [state](const PoseTrack<FishSkeleton>& truth, std::uint64_t seed) { return state->run(truth, seed); };
}

}  // namespace liex
