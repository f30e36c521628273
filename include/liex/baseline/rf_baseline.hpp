// The paper's RF baseline ("Pose Estimation of Fish, Mouse, and Human Hand"): a re-implementation of
// the Kinect-style regression of Shotton et al. (PAMI 2013) with an explicit skeletal model.
//
//   F1 (7 trees, depth 20): every sampled object pixel x votes, per tree, for the object's 3D
//      location (offset from x to the centroid of the joints, camera frame) and its in-plane
//      orientation β (the heading of the base frame's y axis in the image plane, as a (cos β, sin β)
//      vote weighted by orientation_weight_mm in the split gain). Mean shift over all votes gives the
//      location ĉ and the heading β̂.
//   F2 (12 trees, depth 20): its features are turned by β̂ (the object is seen in a canonical
//      heading); every pixel votes, per tree, for all J joints at once (offsets from x, in the frame
//      turned by β̂): P × T whole-pose candidates. Per joint, mean shift over the votes from the
//      seed ĉ + R(β̂)·(mean training pose) picks the mode consistent with F1; the skeleton is then fitted
//      to the J voted positions with PoseFitter (Levenberg–Marquardt, global scale free).
// Features: f = d(x + u/d(x)) − d(x + v/d(x)) (shotton_features.hpp). Leaves: mean-shift modes of
// their labels (learn::RandomForestRegressor). Every choice the paper leaves open is listed in
// docs/rf-baseline.md.
//
// Training is deterministic for any thread count (pixel sampling from make_stream(seed, image),
// forests thread-count independent). estimate() on a const model is thread-safe with one workspace
// per thread and allocates nothing once its workspace has been sized by a first call.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "liex/baseline/shotton_features.hpp"
#include "liex/baseline/vote_modes.hpp"
#include "liex/estimation/cascade.hpp"
#include "liex/estimation/object_view.hpp"
#include "liex/kinematics/fitting.hpp"
#include "liex/kinematics/skeleton_identity.hpp"
#include "liex/learn/random_forest.hpp"
#include "liex/learn/serialize.hpp"

namespace liex::baseline {

using ShottonForest = learn::RandomForestRegressor<ShottonFeature>;

inline learn::ForestParams rf_forest_params(int trees, const char* name) {
  learn::ForestParams p;
  p.trees = trees;
  p.tree.max_depth = 20;  // the paper's L for both forests
  p.name = name;
  return p;
}

/// Parameters; the defaults are the paper's (F1 7 trees, F2 12 trees, depth 20) and, where the paper
/// is silent, ours. Lengths given as 0 are derived from the skeleton's length L (sum of its bones at
/// the model's scale) when training; the trained model stores the resolved values.
struct RFBaselineParams {
  learn::ForestParams f1 = rf_forest_params(7, "rf-baseline F1");
  learn::ForestParams f2 = rf_forest_params(12, "rf-baseline F2");
  int train_pixels = 200;              ///< object pixels sampled per training image
  int test_pixels = 150;               ///< object pixels evaluated per test frame (evenly spaced)
  float offset_half_mm = 0;            ///< feature offsets reach ± this far on the object; 0: 0.75·L
  float second_at_pixel = 0.5f;        ///< probability that a feature's second offset is zero
  float orientation_weight_mm = 0;     ///< F1 label scale of (cos β, sin β); 0: 0.25·L
  float angle_jitter_rad = 0.1f;       ///< σ of the heading noise F2 is trained with (F1's errors)
  bool f1_turn_augmentation = false;   ///< F1 trains each pixel at a random in-plane turn (see docs)
  float location_bandwidth_mm = 0;     ///< mean-shift σ of F1's location votes; 0: 0.1·L
  float orientation_bandwidth = 0.3f;  ///< mean-shift σ of F1's (cos β, sin β) votes
  float joint_bandwidth_mm = 0;        ///< mean-shift σ of F2's joint votes; 0: 0.08·L
  int mean_shift_iterations = 20;
  int mean_shift_seeds = 4;            ///< votes used as extra seeds for F1's modes
  int heading_hypotheses = 2;          ///< 1: trust F1's heading; 2: also try β̂ + π (head/tail flip)
  int fit_iterations = 50;             ///< LM iterations of the skeleton fit
  int threads = 0;                     ///< training threads (0 = all); results do not depend on it
  std::uint64_t seed = 1;              ///< all training randomness (overrides f1.seed / f2.seed)
  bool quiet = false;                  ///< false: progress on stderr
};

template <KinematicModel M>
struct RFBaselineResult {
  using Vector3 = typename M::Vector3;
  JointArray<M, Vector3> positions;  ///< the fitted skeleton's joints (camera frame, mm)
  JointArray<M, Vector3> voted;      ///< F2's voted joint positions before the fit
  typename M::Params params;         ///< the fitted pose
  typename M::Scalar scale = 1;      ///< the fitted global scale
  Vector3 centre = Vector3::Zero();  ///< F1's location (centroid of the joints)
  double f1_heading_rad = 0;         ///< F1's in-plane orientation β̂
  double heading_rad = 0;            ///< the heading of the kept hypothesis (β̂ or β̂ + π)
  int hypothesis = 0;                ///< 0: β̂ kept, 1: β̂ + π
  double vote_support = 0;           ///< mean kernel density of F2's votes at the kept joint modes
  double fit_rms_mm = 0;             ///< RMS distance between fitted and voted joints
  std::size_t nodes_visited = 0;     ///< forest nodes visited (F1 + F2)
  int pixels = 0;                    ///< object pixels evaluated
};

/// Per-thread buffers of RFBaseline::estimate, reused across frames.
template <KinematicModel M>
struct RFBaselineWorkspace {
  ObjectViewWorkspace view;
  std::vector<ObjectPixel> object;
  std::vector<ShottonPixel> pixels;
  std::vector<Eigen::Vector3f> points;
  std::vector<float> location_votes, orientation_votes, joint_votes;
  std::vector<typename M::Vector3> measured, candidate;
  std::optional<PoseFitter<M>> fitter;
};

template <KinematicModel M>
class RFBaseline {
 public:
  using Params = RFBaselineParams;
  using Scalar = typename M::Scalar;
  using Vector3 = typename M::Vector3;
  using Workspace = RFBaselineWorkspace<M>;
  using Result = RFBaselineResult<M>;
  static constexpr const char* kind = "rf-baseline";

  RFBaseline(M model, Params params, ShottonForest f1, ShottonForest f2, std::vector<float> mean_pose)
      : model_(std::move(model)), params_(std::move(params)), f1_(std::move(f1)), f2_(std::move(f2)),
        mean_pose_(std::move(mean_pose)) {
    const int j = model_.num_joints();
    if (f1_.output_dim() != 5 || f2_.output_dim() != 3 * j || static_cast<int>(mean_pose_.size()) != 3 * j ||
        f1_.forest().num_trees() < 1 || f2_.forest().num_trees() < 1)
      throw std::invalid_argument("RFBaseline: forests or mean pose do not match the skeleton's " + std::to_string(j) +
                                  " joints");
  }

  const M& model() const { return model_; }
  const Params& params() const { return params_; }
  const ShottonForest& f1() const { return f1_; }
  const ShottonForest& f2() const { return f2_; }
  /// The mean training pose: joint offsets from the joints' centroid in the heading-aligned frame
  /// (3 floats per joint).
  const std::vector<float>& mean_pose() const { return mean_pose_; }

  /// Σ bone lengths at the model's scale.
  static double skeleton_length(const M& model) {
    double l = 0;
    for (int j = 1; j < model.num_joints(); ++j) l += static_cast<double>(model.scale() * model.offset(j).norm());
    return l;
  }
  /// The centroid of the joints of a frame set.
  static Eigen::Vector3f joint_centroid(const M& model, const JointArray<M, SE3<Scalar>>& frames) {
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    for (int j = 0; j < model.num_joints(); ++j) c += frames[static_cast<std::size_t>(j)].translation().template cast<float>();
    return c / static_cast<float>(model.num_joints());
  }
  /// The in-plane orientation β of a pose: the angle of the base frame's y axis (the bones' home
  /// direction) projected onto the camera's x–y plane.
  static double heading(const JointArray<M, SE3<Scalar>>& frames) {
    const typename SE3<Scalar>::Matrix3 r = frames[0].rotation();
    const auto h = r.col(1);
    return std::atan2(static_cast<double>(h.y()), static_cast<double>(h.x()));
  }

  /// Trains F1 and F2 on the examples (their views must stay alive during the call).
  static RFBaseline train(const M& model, std::span<const TrainingExample<M>> examples, Params p) {
    if (examples.empty()) throw std::invalid_argument("RFBaseline::train: no training examples");
    if (p.train_pixels < 1 || p.test_pixels < 1)
      throw std::invalid_argument("RFBaseline::train: train_pixels and test_pixels must be ≥ 1");
    resolve(model, p);
    const auto t0 = std::chrono::steady_clock::now();
    const int joints = model.num_joints();
    const float fx = std::abs(examples[0].view.camera.fx);
    ShottonSampling sampling{p.offset_half_mm * fx, p.second_at_pixel};
    ShottonPixelSpace fs1(sampling), fs2(sampling);
    std::vector<float> l1, l2;
    std::vector<double> mean_pose(static_cast<std::size_t>(3 * joints), 0.0);
    std::vector<ObjectPixel> object;
    std::vector<std::uint32_t> order;
    const float w = p.orientation_weight_mm;
    for (std::size_t e = 0; e < examples.size(); ++e) {
      const TrainingExample<M>& ex = examples[e];
      if (!ex.view.depth) throw std::invalid_argument("RFBaseline::train: example " + std::to_string(e) + " has no depth view");
      object_pixels(*ex.view.depth, object);
      if (object.empty())
        throw std::invalid_argument("RFBaseline::train: example " + std::to_string(e) + " has no object pixels");
      Rng rng = make_stream(p.seed, e);
      // Partial Fisher–Yates: k distinct pixels, then raster order.
      const auto n = static_cast<std::uint32_t>(object.size());
      const auto k = std::min<std::uint32_t>(n, static_cast<std::uint32_t>(p.train_pixels));
      order.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
      for (std::uint32_t i = 0; i < k; ++i) std::swap(order[i], order[i + uniform_index(rng, n - i)]);
      std::sort(order.begin(), order.begin() + k);
      const double beta = heading(ex.truth);
      const double beta2 = beta + static_cast<double>(p.angle_jitter_rad) * standard_normal<double>(rng);
      const auto c1 = static_cast<float>(std::cos(beta)), s1 = static_cast<float>(std::sin(beta));
      const auto c2 = static_cast<float>(std::cos(beta2)), s2 = static_cast<float>(std::sin(beta2));
      const Eigen::Vector3f centre = joint_centroid(model, ex.truth);
      for (int j = 0; j < joints; ++j) {
        const Eigen::Vector3f d = ex.truth[static_cast<std::size_t>(j)].translation().template cast<float>() - centre;
        mean_pose[static_cast<std::size_t>(3 * j)] += c1 * d.x() + s1 * d.y();
        mean_pose[static_cast<std::size_t>(3 * j + 1)] += -s1 * d.x() + c1 * d.y();
        mean_pose[static_cast<std::size_t>(3 * j + 2)] += d.z();
      }
      for (std::uint32_t i = 0; i < k; ++i) {
        const ObjectPixel& op = object[order[i]];
        const Eigen::Vector3f x = point_of(ex.view, op);
        // F1 in-plane augmentation: features turned by γ see the object turned by −γ.
        const double gamma = p.f1_turn_augmentation ? uniform<double>(rng, -std::numbers::pi, std::numbers::pi) : 0.0;
        const auto cg = static_cast<float>(std::cos(gamma)), sg = static_cast<float>(std::sin(gamma));
        const auto cb = static_cast<float>(std::cos(beta - gamma)), sb = static_cast<float>(std::sin(beta - gamma));
        const ShottonPixel px1 = make_shotton_pixel(ex.view, op.col, op.row, op.depth, cg, sg);
        const ShottonPixel px2 = make_shotton_pixel(ex.view, op.col, op.row, op.depth, c2, s2);
        if (i == 0) {
          fs1.add(&ex.view, px1);
          fs2.add(&ex.view, px2);
        } else {
          fs1.add_same_view(px1);
          fs2.add_same_view(px2);
        }
        const Eigen::Vector3f dc = centre - x;
        l1.insert(l1.end(), {cg * dc.x() + sg * dc.y(), -sg * dc.x() + cg * dc.y(), dc.z(), w * cb, w * sb});
        for (int j = 0; j < joints; ++j) {
          const Eigen::Vector3f d = ex.truth[static_cast<std::size_t>(j)].translation().template cast<float>() - x;
          l2.insert(l2.end(), {c2 * d.x() + s2 * d.y(), -s2 * d.x() + c2 * d.y(), d.z()});
        }
      }
    }
    const int n = fs1.num_samples();
    const Eigen::MatrixXf labels1 = Eigen::Map<const Eigen::MatrixXf>(l1.data(), 5, n);
    const Eigen::MatrixXf labels2 = Eigen::Map<const Eigen::MatrixXf>(l2.data(), 3 * joints, n);
    std::vector<float> mean(mean_pose.size());
    for (std::size_t i = 0; i < mean.size(); ++i)
      mean[i] = static_cast<float>(mean_pose[i] / static_cast<double>(examples.size()));
    if (!p.quiet)
      std::fprintf(stderr, "[rf-baseline] %zu training images, %d pixel samples, offsets ±%.1f mm (%.1f s)\n",
                   examples.size(), n, static_cast<double>(p.offset_half_mm), seconds_since(t0));
    learn::ForestParams fp1 = p.f1, fp2 = p.f2;
    fp1.threads = fp2.threads = p.threads;
    fp1.quiet = fp2.quiet = p.quiet;
    fp1.seed = mix_seed(p.seed ^ 0xF1F1F1F1ULL);
    fp2.seed = mix_seed(p.seed ^ 0xF2F2F2F2ULL);
    ShottonForest f1 = ShottonForest::train(fs1, labels1, fp1);
    ShottonForest f2 = ShottonForest::train(fs2, labels2, fp2);
    if (!p.quiet)
      std::fprintf(stderr, "[rf-baseline] trained: F1 %zu nodes, F2 %zu nodes (%.1f s)\n", f1.forest().num_nodes(),
                   f2.forest().num_nodes(), seconds_since(t0));
    return RFBaseline(model, p, std::move(f1), std::move(f2), std::move(mean));
  }

  /// Estimates the pose seen in an object-only view (make_object_view). Throws for a view without
  /// object pixels.
  Result estimate(const DepthView& view, Workspace& ws) const {
    if (!view.depth) throw std::invalid_argument("RFBaseline::estimate: null depth view");
    const int joints = model_.num_joints();
    object_pixels(*view.depth, ws.object);
    const int n_all = static_cast<int>(ws.object.size());
    if (n_all == 0) throw std::invalid_argument("RFBaseline::estimate: the view has no object pixels");
    const int np = std::min(n_all, std::max(1, params_.test_pixels));
    ws.pixels.resize(static_cast<std::size_t>(np));
    ws.points.resize(static_cast<std::size_t>(np));
    for (int i = 0; i < np; ++i) {  // evenly spaced over the raster order, centred in each stride
      const ObjectPixel& op = ws.object[static_cast<std::size_t>((static_cast<long long>(2 * i + 1) * n_all) / (2 * np))];
      ws.pixels[static_cast<std::size_t>(i)] = make_shotton_pixel(view, op.col, op.row, op.depth);
      ws.points[static_cast<std::size_t>(i)] = point_of(view, op);
    }
    Result r;
    r.pixels = np;
    const DepthImage& image = *view.depth;

    // F1: location and heading votes.
    const auto& forest1 = f1_.forest();
    const int t1 = forest1.num_trees();
    const int nv1 = np * t1;
    ws.location_votes.resize(static_cast<std::size_t>(3 * nv1));
    ws.orientation_votes.resize(static_cast<std::size_t>(2 * nv1));
    const float inv_w = 1.0f / params_.orientation_weight_mm;
    for (int i = 0; i < np; ++i) {
      const ShottonEvaluator eval{&image, ws.pixels[static_cast<std::size_t>(i)]};
      const Eigen::Vector3f& x = ws.points[static_cast<std::size_t>(i)];
      for (int t = 0; t < t1; ++t) {
        const float* leaf = forest1.leaf_for(t, eval, &r.nodes_visited);
        const auto v = static_cast<std::size_t>(i * t1 + t);
        for (int k = 0; k < 3; ++k) ws.location_votes[3 * v + static_cast<std::size_t>(k)] = x(k) + leaf[k];
        ws.orientation_votes[2 * v] = leaf[3] * inv_w;
        ws.orientation_votes[2 * v + 1] = leaf[4] * inv_w;
      }
    }
    const int iters = params_.mean_shift_iterations, seeds = params_.mean_shift_seeds;
    const VotePoint<3> loc = densest_vote_mode<3>(ws.location_votes.data(), nv1, params_.location_bandwidth_mm, seeds, iters);
    const VotePoint<2> ori = densest_vote_mode<2>(ws.orientation_votes.data(), nv1, params_.orientation_bandwidth, seeds, iters);
    const double beta = std::atan2(static_cast<double>(ori[1]), static_cast<double>(ori[0]));
    r.f1_heading_rad = beta;
    r.centre = Vector3(static_cast<Scalar>(loc[0]), static_cast<Scalar>(loc[1]), static_cast<Scalar>(loc[2]));

    // F2: whole-pose votes in the frame turned by each heading hypothesis (β̂, then β̂ + π), per
    // joint contiguous; the hypothesis whose joint modes gather the most votes (summed kernel
    // density) is kept.
    const auto& forest2 = f2_.forest();
    const int t2 = forest2.num_trees();
    const int nv2 = np * t2;
    ws.joint_votes.resize(static_cast<std::size_t>(3 * nv2) * static_cast<std::size_t>(joints));
    if (!ws.fitter) {
      ws.fitter.emplace(model_, fit_options());
      ws.measured.resize(static_cast<std::size_t>(joints));
      ws.candidate.resize(static_cast<std::size_t>(joints));
    }
    r.voted = make_joint_array<Vector3>(model_, Vector3::Zero());
    double best_support = -1.0;
    const int hypotheses = std::max(1, params_.heading_hypotheses);
    for (int h = 0; h < hypotheses; ++h) {
      const double beta_h = beta + h * std::numbers::pi;
      const auto ch = static_cast<float>(std::cos(beta_h)), sh = static_cast<float>(std::sin(beta_h));
      for (int i = 0; i < np; ++i) {
        ShottonPixel px = ws.pixels[static_cast<std::size_t>(i)];
        px.c = ch;
        px.s = sh;
        const ShottonEvaluator eval{&image, px};
        const Eigen::Vector3f& x = ws.points[static_cast<std::size_t>(i)];
        for (int t = 0; t < t2; ++t) {
          const float* leaf = forest2.leaf_for(t, eval, &r.nodes_visited);
          const auto v = static_cast<std::size_t>(i * t2 + t);
          for (int j = 0; j < joints; ++j) {
            const float* a = leaf + 3 * j;
            float* out = ws.joint_votes.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(3 * nv2) + 3 * v;
            out[0] = x.x() + ch * a[0] - sh * a[1];
            out[1] = x.y() + sh * a[0] + ch * a[1];
            out[2] = x.z() + a[2];
          }
        }
      }
      double support = 0.0;
      for (int j = 0; j < joints; ++j) {
        const float* votes = ws.joint_votes.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(3 * nv2);
        const float* m = mean_pose_.data() + 3 * j;
        VotePoint<3> x{loc[0] + ch * m[0] - sh * m[1], loc[1] + sh * m[0] + ch * m[1], loc[2] + m[2]};
        double density = mean_shift_from<3>(votes, nv2, x, params_.joint_bandwidth_mm, iters);
        if (!(density > 0.0)) x = densest_vote_mode<3>(votes, nv2, params_.joint_bandwidth_mm, seeds, iters, &density);
        support += density;
        if (h == 0) ws.measured[static_cast<std::size_t>(j)] = Eigen::Vector3f(x[0], x[1], x[2]).template cast<Scalar>();
        else ws.candidate[static_cast<std::size_t>(j)] = Eigen::Vector3f(x[0], x[1], x[2]).template cast<Scalar>();
      }
      support /= static_cast<double>(nv2) * static_cast<double>(joints);
      if (h > 0 && support > best_support) std::swap(ws.measured, ws.candidate);
      if (support > best_support) {
        best_support = support;
        r.heading_rad = std::remainder(beta_h, 2.0 * std::numbers::pi);
        r.hypothesis = h;
      }
    }
    r.vote_support = best_support;
    for (int j = 0; j < joints; ++j) r.voted[static_cast<std::size_t>(j)] = ws.measured[static_cast<std::size_t>(j)];
    const auto& fit = ws.fitter->fit(std::span<const Vector3>(ws.measured));
    r.positions = fit.positions;
    r.params = fit.params;
    r.scale = fit.scale;
    r.fit_rms_mm = static_cast<double>(fit.rms_residual);
    return r;
  }

  /// The same from a full depth frame: foreground extraction and crop first.
  template <class S>
  Result estimate(const DepthImage& depth, const PinholeCamera<S>& camera, const ObjectViewOptions& options,
                  Workspace& ws) const {
    Eigen::Vector3d start;
    const DepthView view = make_object_view(depth, camera, options, ws.view, start);
    return estimate(view, ws);
  }

  // ---- model files ----
  void write(ByteWriter& w) const {
    w.put<std::uint32_t>(kPayloadVersion);
    w.put<std::int32_t>(model_.num_joints());
    w.put<std::int32_t>(model_.num_dofs());
    const Params& p = params_;
    for (int v : {p.f1.trees, p.f1.tree.max_depth, p.f2.trees, p.f2.tree.max_depth, p.train_pixels, p.test_pixels,
                  p.mean_shift_iterations, p.mean_shift_seeds, p.fit_iterations, p.heading_hypotheses,
                  p.f1_turn_augmentation ? 1 : 0})
      w.put<std::int32_t>(v);
    for (float v : {p.offset_half_mm, p.second_at_pixel, p.orientation_weight_mm, p.angle_jitter_rad,
                    p.location_bandwidth_mm, p.orientation_bandwidth, p.joint_bandwidth_mm})
      w.put<float>(v);
    w.put<std::uint64_t>(p.seed);
    w.put_vector(mean_pose_);
    learn::write_flat_forest(w, f1_.forest());
    learn::write_flat_forest(w, f2_.forest());
  }

  static RFBaseline read(ByteReader& r, const M& model) {
    const auto version = r.get<std::uint32_t>("rf-baseline payload version");
    if (version != kPayloadVersion)
      r.fail("rf-baseline payload version " + std::to_string(version) + " is not supported (this build reads " +
             std::to_string(kPayloadVersion) + ")");
    const auto joints = r.get<std::int32_t>("joint count");
    const auto dofs = r.get<std::int32_t>("DoF count");
    if (joints != model.num_joints() || dofs != model.num_dofs())
      r.fail("model is for a skeleton with " + std::to_string(joints) + " joints / " + std::to_string(dofs) +
             " DoF, but the given skeleton has " + std::to_string(model.num_joints()) + " / " +
             std::to_string(model.num_dofs()));
    Params p;
    p.quiet = true;
    int* ints[] = {&p.f1.trees, &p.f1.tree.max_depth, &p.f2.trees, &p.f2.tree.max_depth, &p.train_pixels,
                   &p.test_pixels, &p.mean_shift_iterations, &p.mean_shift_seeds, &p.fit_iterations,
                   &p.heading_hypotheses};
    for (int* v : ints) *v = r.get<std::int32_t>("rf-baseline parameter");
    p.f1_turn_augmentation = r.get<std::int32_t>("rf-baseline parameter") != 0;
    float* floats[] = {&p.offset_half_mm, &p.second_at_pixel, &p.orientation_weight_mm, &p.angle_jitter_rad,
                       &p.location_bandwidth_mm, &p.orientation_bandwidth, &p.joint_bandwidth_mm};
    for (float* v : floats) *v = r.get<float>("rf-baseline parameter");
    p.seed = r.get<std::uint64_t>("rf-baseline seed");
    if (p.test_pixels < 1 || p.mean_shift_iterations < 0 || p.mean_shift_seeds < 0 || p.fit_iterations < 0 ||
        p.heading_hypotheses < 1 || p.heading_hypotheses > 2)
      r.fail("invalid rf-baseline parameters (pixel or iteration counts)");
    for (float v : {p.orientation_weight_mm, p.location_bandwidth_mm, p.orientation_bandwidth, p.joint_bandwidth_mm})
      if (!(v > 0.0f) || !std::isfinite(v)) r.fail("invalid rf-baseline parameters (weights and bandwidths must be > 0)");
    auto mean = r.get_vector<float>("rf-baseline mean pose");
    if (static_cast<int>(mean.size()) != 3 * joints) r.fail("rf-baseline mean pose has the wrong size");
    auto f1 = learn::read_flat_forest<ShottonFeature>(r);
    auto f2 = learn::read_flat_forest<ShottonFeature>(r);
    if (f1.leaf_size() != 5 || f1.num_trees() < 1) r.fail("rf-baseline forest F1 has the wrong leaf size or no trees");
    if (f2.leaf_size() != 3 * joints || f2.num_trees() < 1)
      r.fail("rf-baseline forest F2 has the wrong leaf size or no trees");
    return RFBaseline(model, p, ShottonForest(std::move(f1)), ShottonForest(std::move(f2)), std::move(mean));
  }

  /// Saves as a model file of kind "rf-baseline" recording the skeleton's identity
  /// (kinematics/skeleton_identity.hpp).
  void save(const std::filesystem::path& path) const {
    ByteWriter w;
    write(w);
    save_model_file(path, {kModelFormatVersion, kind, skeleton_identity(model_), w.take()});
  }
  /// Loads a model saved for `model`'s skeleton; any other file (kind, skeleton, version,
  /// truncation, corruption) raises an error naming the file and the problem.
  static RFBaseline load(const std::filesystem::path& path, const M& model) {
    const auto c = load_model_file(path, kind, skeleton_identity(model));
    ByteReader r(c.payload, "model file '" + path.string() + "'");
    RFBaseline b = read(r, model);
    r.expect_end();
    return b;
  }

 private:
  static constexpr std::uint32_t kPayloadVersion = 1;

  static double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  /// Camera-frame point of an object pixel (its centre).
  static Eigen::Vector3f point_of(const DepthView& view, const ObjectPixel& op) {
    return view.camera.unproject(static_cast<float>(op.col) + 0.5f, static_cast<float>(op.row) + 0.5f, op.depth);
  }
  static void resolve(const M& model, Params& p) {
    const auto l = static_cast<float>(skeleton_length(model));
    if (!(l > 0.0f)) throw std::invalid_argument("RFBaseline::train: the skeleton has zero length");
    if (!(p.offset_half_mm > 0.0f)) p.offset_half_mm = 0.75f * l;
    if (!(p.orientation_weight_mm > 0.0f)) p.orientation_weight_mm = 0.25f * l;
    if (!(p.location_bandwidth_mm > 0.0f)) p.location_bandwidth_mm = 0.1f * l;
    if (!(p.joint_bandwidth_mm > 0.0f)) p.joint_bandwidth_mm = 0.08f * l;
    if (!(p.orientation_bandwidth > 0.0f)) p.orientation_bandwidth = 0.3f;
  }
  FitOptions<Scalar> fit_options() const {
    FitOptions<Scalar> o;
    o.warm_start = false;  // every frame on its own: results do not depend on frame order
    o.max_iterations = params_.fit_iterations;
    o.up = -Eigen::Matrix<Scalar, 3, 1>::UnitZ();  // object z toward the camera (camera z looks away)
    return o;
  }

  M model_;
  Params params_;
  ShottonForest f1_, f2_;
  std::vector<float> mean_pose_;
};

}  // namespace liex::baseline
