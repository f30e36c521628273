// Model files of the estimation objects: cascades, learned metrics, estimator options and whole
// PoseEstimators, in the versioned LIEXMODL container of liex/io/model_file.hpp.
//
// Container kinds: "cascade", "metric", "estimator"; the container's skeleton field holds
// skeleton_identity(model) (liex/kinematics/skeleton_identity.hpp), so a mouse model cannot be
// loaded for the fish, nor for a mouse skeleton with other bone lengths. Payloads (little-endian,
// strings are u64 length + bytes, bools are one byte 0/1):
//
//   cascade   := string learner kind | i32 rounds C | u64 stage count | stage*
//   stage     := i32 joint | i32 round | learner           (learn/serialize.hpp's write_learner)
//   metric    := string learner kind | learner
//   options   := EstimatorOptions field by field (write_estimator_options below)
//   estimator := f64 skeleton scale | string cascade learner kind | string metric learner kind |
//                options | cascade | metric [| check]
//   check     := string "head-tail check" | bool in use | f32 E_rev (mm) | string learner kind | learner
//                (the optional head/tail check R_o; files without one end after the metric, as
//                before it existed)
//
// The learner kind ("forest-regressor", "fern-regressor", …) is checked on load, so a forest cascade
// is never read as a fern cascade. Loading validates everything a later prediction relies on and
// names the file and the problem: stage joints in range, with DoF, in Algorithm 2's order (joint,
// then round, strictly increasing) and rounds in 1..C; every stage's output dimension equal to its
// joint's DoF count and the metric's equal to 1; feature anchors in range (0 for cascade stages,
// < J for the metric) and every offset, threshold and leaf value finite; at least one tree/fern per
// learner; option ranges (see validate_estimator_options). An estimator also records the global scale
// of the skeleton it was trained with (it sets the scale of the initial poses); loading it for a
// model of another scale is an error.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "liex/estimation/estimator.hpp"
#include "liex/io/binary.hpp"
#include "liex/io/model_file.hpp"
#include "liex/kinematics/skeleton_identity.hpp"
#include "liex/learn/serialize.hpp"

namespace liex {

inline constexpr const char* kCascadeModelKind = "cascade";
inline constexpr const char* kMetricModelKind = "metric";
inline constexpr const char* kEstimatorModelKind = "estimator";

namespace estimation_io_detail {

inline void put_bool(ByteWriter& w, bool b) { w.put<std::uint8_t>(b ? 1 : 0); }
inline bool get_bool(ByteReader& r, const char* what) {
  const auto v = r.get<std::uint8_t>(what);
  if (v > 1) r.fail(std::string(what) + ": invalid boolean byte " + std::to_string(v));
  return v == 1;
}

// The features, thresholds and leaf values of the supported learners.
template <class F, class Fn>
void for_each_feature(const learn::RandomForestRegressor<F>& m, Fn&& fn) {
  for (const auto& n : m.forest().nodes())
    if (!n.is_leaf()) fn(n.feature);
}
template <class F, class Fn>
void for_each_feature(const learn::RandomFernRegressor<F>& m, Fn&& fn) {
  for (const auto& f : m.features()) fn(f);
}
template <class F>
bool values_finite(const learn::RandomForestRegressor<F>& m) {
  for (const auto& n : m.forest().nodes())
    if (!n.is_leaf() && !std::isfinite(n.threshold)) return false;
  for (float v : m.forest().leaves())
    if (!std::isfinite(v)) return false;
  return true;
}
template <class F>
bool values_finite(const learn::RandomFernRegressor<F>& m) {
  for (float v : m.thresholds())
    if (!std::isfinite(v)) return false;
  for (float v : m.leaves())
    if (!std::isfinite(v)) return false;
  return true;
}
template <class F>
int num_members(const learn::RandomForestRegressor<F>& m) { return m.forest().num_trees(); }
template <class F>
int num_members(const learn::RandomFernRegressor<F>& m) { return m.num_ferns(); }

/// Checks a loaded learner: output size, at least one tree/fern, feature anchors < `anchors`,
/// finite offsets, thresholds and leaves. `what` names it in the error ("cascade stage 3").
template <class Learner>
void check_learner(ByteReader& r, const Learner& l, int output_dim, int anchors, const std::string& what) {
  if (l.output_dim() != output_dim)
    r.fail(what + ": learner predicts " + std::to_string(l.output_dim()) + " values, expected " +
           std::to_string(output_dim));
  if (num_members(l) < 1) r.fail(what + ": learner has no trees/ferns");
  std::string problem;
  for_each_feature(l, [&](const PoseIndexedFeature& f) {
    if (!problem.empty()) return;
    if (f.anchor < 0 || f.anchor >= anchors)
      problem = "feature anchor " + std::to_string(f.anchor) + " out of range (0.." + std::to_string(anchors - 1) + ")";
    for (int k = 0; k < 3 && problem.empty(); ++k)
      if (!std::isfinite(f.u[k]) || !std::isfinite(f.v[k])) problem = "non-finite feature offset";
  });
  if (!problem.empty()) r.fail(what + ": " + problem);
  if (!values_finite(l)) r.fail(what + ": non-finite threshold or leaf value");
}

template <class Learner>
void expect_learner_kind(ByteReader& r, const char* object) {
  const std::string kind = r.get_string("learner kind");
  const std::string expected = learn::LearnerTraits<Learner>::kind;
  if (kind != expected)
    r.fail(std::string(object) + " uses a '" + kind + "' learner, expected '" + expected + "'");
}

inline std::string source_of(const std::filesystem::path& path) { return "model file '" + path.string() + "'"; }

/// Decodes the container and checks kind and skeleton (with a clearer message than decode_model's
/// when only the structure or bone lengths differ).
inline ModelContainer open_container(std::span<const std::uint8_t> bytes, const std::string& source, const char* kind,
                                     const std::string& identity) {
  ModelContainer c = decode_model(bytes, source, kind);
  if (c.skeleton != identity) {
    std::string msg = source + ": wrong skeleton: the model was trained for '" + c.skeleton + "', this skeleton is '" +
                      identity + "'";
    if (skeleton_name_of_identity(c.skeleton) == skeleton_name_of_identity(identity))
      msg += " (same skeleton name, but different joints, DoF or bone lengths)";
    throw std::runtime_error(msg);
  }
  return c;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::vector<std::uint8_t> bytes;
  io_detail::read_file("model file", path, bytes);
  return bytes;
}

}  // namespace estimation_io_detail

// --- EstimatorOptions ------------------------------------------------------------------------------

inline void write_estimator_options(ByteWriter& w, const EstimatorOptions& o) {
  using estimation_io_detail::put_bool;
  w.put<std::int32_t>(o.candidates);
  // Only the consensus selection carries its share (selection byte 2), and its radius when it has
  // one (byte 3), so files of the other selections, and of the consensus without a radius, are as
  // before the radius existed.
  const bool consensus = o.selection == CandidateSelection::metric_consensus;
  const bool radius = consensus && o.consensus_radius < std::numeric_limits<double>::infinity();
  w.put<std::uint8_t>(radius ? std::uint8_t{3} : static_cast<std::uint8_t>(o.selection));
  if (consensus) w.put<double>(o.consensus_fraction);
  if (radius) w.put<double>(o.consensus_radius);
  w.put<std::int32_t>(o.threads);
  // InitialPoseOptions
  w.put<double>(o.initial.scale_min);
  w.put<double>(o.initial.scale_max);
  // Flags: bit 0 stratified angles, bit 1 both faces, bit 2 area scale (its f64 follows the centring
  // byte); files without the last two are as before they existed (0 or 1).
  const bool area = o.initial.area_scale > 0;
  w.put<std::uint8_t>(static_cast<std::uint8_t>((o.initial.stratified_angles ? 1 : 0) | (o.initial.both_faces ? 2 : 0) |
                                                (area ? 4 : 0)));
  put_bool(w, o.initial.centre_skeleton);
  if (area) w.put<double>(o.initial.area_scale);
  // ObjectViewOptions / ForegroundOptions
  const ForegroundOptions& f = o.view.foreground;
  w.put<std::int32_t>(o.view.margin_px);
  w.put<float>(f.near);
  w.put<float>(f.far);
  w.put<float>(f.background_at_or_above);
  put_bool(w, f.roi.has_value());
  const PixelBox roi = f.roi.value_or(PixelBox{});
  w.put<std::int32_t>(roi.u0);
  w.put<std::int32_t>(roi.v0);
  w.put<std::int32_t>(roi.u1);
  w.put<std::int32_t>(roi.v1);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(f.plane_mode));
  for (int k = 0; k < 3; ++k) w.put<double>(f.plane.normal[k]);
  w.put<double>(f.plane.offset);
  w.put<float>(f.plane_margin);
  w.put<std::int32_t>(f.border_width);
  w.put<std::int32_t>(f.plane_fit.iterations);
  w.put<double>(f.plane_fit.threshold);
  w.put<double>(f.plane_fit.min_inlier_fraction);
  w.put<std::int32_t>(f.plane_fit.refinements);
  w.put<std::uint64_t>(f.plane_fit.seed);
  w.put<float>(f.band_from_nearest);
  w.put<std::int32_t>(f.nearest_outliers);
  put_bool(w, f.largest_component);
  w.put<std::uint8_t>(static_cast<std::uint8_t>(static_cast<int>(f.connectivity)));
  w.put<std::int32_t>(f.min_pixels);
  put_bool(w, f.compute_cloud);
}

/// The first problem of `o`, or "" when its ranges are sane: K_t in 1..100000, a consensus fraction
/// in (0, 1] and a radius > 0 (metric_consensus), threads in 0..256,
/// 0 < scale_min ≤ scale_max (finite), an area scale ≥ 0 (finite), margin in 0..100000 px, near ≥ 0 and near ≤ far (far and the
/// background cut may be +∞, not NaN), a finite non-zero plane normal and finite plane offset and
/// margin, border width ≥ 1, RANSAC iterations ≥ 1, threshold > 0, inlier fraction in [0, 1],
/// refinements ≥ 0, band ≥ 0 (finite), outliers ≥ 0, min_pixels ≥ 1, an ROI with u0 ≤ u1, v0 ≤ v1.
inline std::string validate_estimator_options(const EstimatorOptions& o) {
  const auto fin = [](double x) { return std::isfinite(x); };
  const ForegroundOptions& f = o.view.foreground;
  if (o.candidates < 1 || o.candidates > 100000) return "candidates K_t " + std::to_string(o.candidates) + " out of range 1..100000";
  if (o.selection == CandidateSelection::metric_consensus && !(o.consensus_fraction > 0 && o.consensus_fraction <= 1))
    return "consensus fraction " + std::to_string(o.consensus_fraction) + " is not in (0, 1]";
  if (o.selection == CandidateSelection::metric_consensus && !(o.consensus_radius > 0))
    return "consensus radius " + std::to_string(o.consensus_radius) + " is not > 0 (+inf: no radius)";
  if (o.threads < 0 || o.threads > 256) return "threads " + std::to_string(o.threads) + " out of range 0..256";
  if (!(fin(o.initial.scale_min) && fin(o.initial.scale_max) && o.initial.scale_min > 0 &&
        o.initial.scale_min <= o.initial.scale_max))
    return "initial pose scale range [" + std::to_string(o.initial.scale_min) + ", " + std::to_string(o.initial.scale_max) +
           "] is not 0 < min <= max";
  if (!(std::isfinite(o.initial.area_scale) && o.initial.area_scale >= 0))
    return "initial area scale " + std::to_string(o.initial.area_scale) + " is not finite and >= 0 (0: none)";
  if (o.view.margin_px < 0 || o.view.margin_px > 100000) return "view margin " + std::to_string(o.view.margin_px) + " px out of range";
  if (!(fin(f.near) && f.near >= 0 && !std::isnan(f.far) && f.near <= f.far)) return "foreground depth range is not 0 <= near <= far";
  if (std::isnan(f.background_at_or_above)) return "foreground background cut is NaN";
  if (f.roi && (f.roi->u1 < f.roi->u0 || f.roi->v1 < f.roi->v0)) return "foreground region of interest has u1 < u0 or v1 < v0";
  if (!(f.plane.normal.allFinite() && f.plane.normal.norm() > 0 && fin(f.plane.offset) && fin(f.plane_margin)))
    return "background plane is not finite (or has a zero normal)";
  if (f.border_width < 1) return "plane-fit border width " + std::to_string(f.border_width) + " < 1";
  if (f.plane_fit.iterations < 1 || !(f.plane_fit.threshold > 0) || !fin(f.plane_fit.threshold) ||
      !(f.plane_fit.min_inlier_fraction >= 0 && f.plane_fit.min_inlier_fraction <= 1) || f.plane_fit.refinements < 0)
    return "plane-fit RANSAC options out of range";
  if (!(fin(f.band_from_nearest) && f.band_from_nearest >= 0) || f.nearest_outliers < 0)
    return "foreground depth band or outlier count is negative";
  if (f.min_pixels < 1) return "foreground min_pixels " + std::to_string(f.min_pixels) + " < 1";
  return {};
}

inline EstimatorOptions read_estimator_options(ByteReader& r) {
  using estimation_io_detail::get_bool;
  EstimatorOptions o;
  o.candidates = r.get<std::int32_t>("candidates");
  const auto selection = r.get<std::uint8_t>("candidate selection");
  if (selection > 3) r.fail("unknown candidate selection " + std::to_string(selection));
  o.selection = selection == 3 ? CandidateSelection::metric_consensus : static_cast<CandidateSelection>(selection);
  if (o.selection == CandidateSelection::metric_consensus) o.consensus_fraction = r.get<double>("consensus fraction");
  // Byte 2 is the consensus without a vote (files from before the radius existed).
  o.consensus_radius = selection == 3 ? r.get<double>("consensus radius") : std::numeric_limits<double>::infinity();
  o.threads = r.get<std::int32_t>("threads");
  o.initial.scale_min = r.get<double>("initial scale min");
  o.initial.scale_max = r.get<double>("initial scale max");
  const auto flags = r.get<std::uint8_t>("initial pose flags");
  if (flags > 7) r.fail("initial pose flags: invalid byte " + std::to_string(flags));
  o.initial.stratified_angles = (flags & 1) != 0;
  o.initial.both_faces = (flags & 2) != 0;
  o.initial.centre_skeleton = get_bool(r, "centre skeleton");
  if (flags & 4) o.initial.area_scale = r.get<double>("initial area scale");
  ForegroundOptions& f = o.view.foreground;
  o.view.margin_px = r.get<std::int32_t>("view margin");
  f.near = r.get<float>("foreground near");
  f.far = r.get<float>("foreground far");
  f.background_at_or_above = r.get<float>("foreground background cut");
  const bool has_roi = get_bool(r, "foreground roi flag");
  PixelBox roi;
  roi.u0 = r.get<std::int32_t>("roi");
  roi.v0 = r.get<std::int32_t>("roi");
  roi.u1 = r.get<std::int32_t>("roi");
  roi.v1 = r.get<std::int32_t>("roi");
  if (has_roi) f.roi = roi;
  const auto plane_mode = r.get<std::uint8_t>("background plane mode");
  if (plane_mode > 2) r.fail("unknown background plane mode " + std::to_string(plane_mode));
  f.plane_mode = static_cast<BackgroundPlane>(plane_mode);
  for (int k = 0; k < 3; ++k) f.plane.normal[k] = r.get<double>("plane normal");
  f.plane.offset = r.get<double>("plane offset");
  f.plane_margin = r.get<float>("plane margin");
  f.border_width = r.get<std::int32_t>("border width");
  f.plane_fit.iterations = r.get<std::int32_t>("plane-fit iterations");
  f.plane_fit.threshold = r.get<double>("plane-fit threshold");
  f.plane_fit.min_inlier_fraction = r.get<double>("plane-fit inlier fraction");
  f.plane_fit.refinements = r.get<std::int32_t>("plane-fit refinements");
  f.plane_fit.seed = r.get<std::uint64_t>("plane-fit seed");
  f.band_from_nearest = r.get<float>("foreground band");
  f.nearest_outliers = r.get<std::int32_t>("foreground nearest outliers");
  f.largest_component = get_bool(r, "largest component");
  const auto conn = r.get<std::uint8_t>("connectivity");
  if (conn != 4 && conn != 8) r.fail("connectivity " + std::to_string(conn) + " is neither 4 nor 8");
  f.connectivity = static_cast<Connectivity>(conn);
  f.min_pixels = r.get<std::int32_t>("foreground min pixels");
  f.compute_cloud = get_bool(r, "compute cloud");
  if (const std::string problem = validate_estimator_options(o); !problem.empty())
    r.fail("estimator options: " + problem);
  return o;
}

// --- Cascade ---------------------------------------------------------------------------------------

template <KinematicModel M, class Learner>
void write_cascade(ByteWriter& w, const Cascade<M, Learner>& c) {
  w.put_string(learn::LearnerTraits<Learner>::kind);
  w.put<std::int32_t>(c.rounds());
  w.put<std::uint64_t>(c.stages().size());
  for (const auto& s : c.stages()) {
    w.put<std::int32_t>(s.joint);
    w.put<std::int32_t>(s.round);
    learn::write_learner(w, s.model);
  }
}

template <KinematicModel M, class Learner>
Cascade<M, Learner> read_cascade(ByteReader& r, const M& model) {
  estimation_io_detail::expect_learner_kind<Learner>(r, "cascade");
  const auto rounds = r.get<std::int32_t>("cascade rounds");
  if (rounds < 1 || rounds > 1000) r.fail("cascade rounds " + std::to_string(rounds) + " out of range 1..1000");
  const std::size_t n = r.get_count("cascade stage count", 8);
  if (n == 0) r.fail("cascade has no stages");
  using Stage = typename Cascade<M, Learner>::Stage;
  std::vector<Stage> stages;
  stages.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string what = "cascade stage " + std::to_string(i);
    const auto joint = r.get<std::int32_t>("stage joint");
    const auto round = r.get<std::int32_t>("stage round");
    if (joint < 0 || joint >= model.num_joints())
      r.fail(what + ": joint " + std::to_string(joint) + " out of range (the skeleton has " +
             std::to_string(model.num_joints()) + " joints)");
    const int dim = model.dof(joint).count();
    if (dim == 0) r.fail(what + ": joint " + std::to_string(joint) + " has no degrees of freedom");
    if (round < 1 || round > rounds)
      r.fail(what + ": round " + std::to_string(round) + " out of range 1.." + std::to_string(rounds));
    if (!stages.empty() && !(joint > stages.back().joint || (joint == stages.back().joint && round > stages.back().round)))
      r.fail(what + ": stages are not in Algorithm 2's order (joint, then round, increasing)");
    Learner learner = learn::LearnerTraits<Learner>::read(r);
    estimation_io_detail::check_learner(r, learner, dim, 1, what);
    stages.push_back({joint, round, std::move(learner)});
  }
  return Cascade<M, Learner>(rounds, std::move(stages));
}

// --- LearnedMetric ---------------------------------------------------------------------------------

template <KinematicModel M, class Learner>
void write_metric(ByteWriter& w, const LearnedMetric<M, Learner>& m) {
  w.put_string(learn::LearnerTraits<Learner>::kind);
  learn::write_learner(w, m.learner());
}

template <KinematicModel M, class Learner>
LearnedMetric<M, Learner> read_metric(ByteReader& r, const M& model) {
  estimation_io_detail::expect_learner_kind<Learner>(r, "metric");
  Learner learner = learn::LearnerTraits<Learner>::read(r);
  estimation_io_detail::check_learner(r, learner, 1, model.num_joints(), "metric");
  return LearnedMetric<M, Learner>(std::move(learner));
}

// --- HeadTailCheck ---------------------------------------------------------------------------------

inline constexpr const char* kHeadTailCheckTag = "head-tail check";

template <KinematicModel M, class Learner>
void write_head_tail_check(ByteWriter& w, const HeadTailCheck<M, Learner>& c, bool in_use) {
  w.put_string(kHeadTailCheckTag);
  estimation_io_detail::put_bool(w, in_use);
  w.put<float>(c.reversed_error_mm());
  w.put_string(learn::LearnerTraits<Learner>::kind);
  learn::write_learner(w, c.learner());
}

/// Reads a check written by write_head_tail_check; `in_use` receives its flag.
template <KinematicModel M, class Learner>
HeadTailCheck<M, Learner> read_head_tail_check(ByteReader& r, const M& model, bool& in_use) {
  const std::string tag = r.get_string("estimator section tag");
  if (tag != kHeadTailCheckTag) r.fail("unknown estimator section '" + tag + "' after the metric (expected '" + kHeadTailCheckTag + "')");
  in_use = estimation_io_detail::get_bool(r, "head/tail check in use");
  const auto reversed_mm = r.get<float>("head/tail check reversed error");
  if (!(std::isfinite(reversed_mm) && reversed_mm >= 0))
    r.fail("head/tail check: reversed error " + std::to_string(reversed_mm) + " mm is not finite and >= 0");
  estimation_io_detail::expect_learner_kind<Learner>(r, "head/tail check");
  Learner learner = learn::LearnerTraits<Learner>::read(r);
  estimation_io_detail::check_learner(r, learner, 1, model.num_joints(), "head/tail check");
  return HeadTailCheck<M, Learner>(std::move(learner), reversed_mm);
}

// --- PoseEstimator ---------------------------------------------------------------------------------

template <KinematicModel M, class L1, class L2>
void write_estimator(ByteWriter& w, const PoseEstimator<M, L1, L2>& e) {
  w.put<double>(static_cast<double>(e.model().scale()));
  w.put_string(learn::LearnerTraits<L1>::kind);
  w.put_string(learn::LearnerTraits<L2>::kind);
  write_estimator_options(w, e.options());
  write_cascade(w, e.cascade());
  write_metric(w, e.metric());
  if (e.head_tail_check()) write_head_tail_check(w, *e.head_tail_check(), e.options().head_tail_check);
}

template <KinematicModel M, class L1, class L2>
PoseEstimator<M, L1, L2> read_estimator(ByteReader& r, const M& model) {
  const auto scale = r.get<double>("skeleton scale");
  if (!(std::isfinite(scale) && scale > 0)) r.fail("skeleton scale " + std::to_string(scale) + " is not finite and > 0");
  const auto have = static_cast<double>(model.scale());
  if (std::abs(scale - have) > 1e-9 * std::max(1.0, std::abs(scale)))
    r.fail("the estimator was trained with skeleton scale " + std::to_string(scale) + ", the given model has scale " +
           std::to_string(have));
  estimation_io_detail::expect_learner_kind<L1>(r, "estimator cascade");
  estimation_io_detail::expect_learner_kind<L2>(r, "estimator metric");
  EstimatorOptions o = read_estimator_options(r);
  auto cascade = read_cascade<M, L1>(r, model);
  auto metric = read_metric<M, L2>(r, model);
  std::optional<HeadTailCheck<M, L2>> check;
  if (r.remaining() > 0) {
    bool in_use = true;
    check = read_head_tail_check<M, L2>(r, model, in_use);
    o.head_tail_check = in_use;
  }
  PoseEstimator<M, L1, L2> e(model, std::move(cascade), std::move(metric), o);
  e.set_head_tail_check(std::move(check));
  return e;
}

// --- Whole files -----------------------------------------------------------------------------------

template <KinematicModel M, class Learner>
std::vector<std::uint8_t> encode_cascade(const M& model, const Cascade<M, Learner>& c) {
  ByteWriter w;
  write_cascade(w, c);
  return encode_model({kModelFormatVersion, kCascadeModelKind, skeleton_identity(model), w.take()});
}
template <KinematicModel M, class Learner>
Cascade<M, Learner> decode_cascade(std::span<const std::uint8_t> bytes, const std::string& source, const M& model) {
  const auto c = estimation_io_detail::open_container(bytes, source, kCascadeModelKind, skeleton_identity(model));
  ByteReader r(c.payload, source);
  auto cascade = read_cascade<M, Learner>(r, model);
  r.expect_end();
  return cascade;
}

template <KinematicModel M, class Learner>
std::vector<std::uint8_t> encode_metric(const M& model, const LearnedMetric<M, Learner>& m) {
  ByteWriter w;
  write_metric(w, m);
  return encode_model({kModelFormatVersion, kMetricModelKind, skeleton_identity(model), w.take()});
}
template <KinematicModel M, class Learner>
LearnedMetric<M, Learner> decode_metric(std::span<const std::uint8_t> bytes, const std::string& source, const M& model) {
  const auto c = estimation_io_detail::open_container(bytes, source, kMetricModelKind, skeleton_identity(model));
  ByteReader r(c.payload, source);
  auto metric = read_metric<M, Learner>(r, model);
  r.expect_end();
  return metric;
}

template <KinematicModel M, class L1, class L2>
std::vector<std::uint8_t> encode_estimator(const PoseEstimator<M, L1, L2>& e) {
  ByteWriter w;
  write_estimator(w, e);
  return encode_model({kModelFormatVersion, kEstimatorModelKind, skeleton_identity(e.model()), w.take()});
}
template <KinematicModel M, class L1, class L2>
PoseEstimator<M, L1, L2> decode_estimator(std::span<const std::uint8_t> bytes, const std::string& source,
                                          const M& model) {
  const auto c = estimation_io_detail::open_container(bytes, source, kEstimatorModelKind, skeleton_identity(model));
  ByteReader r(c.payload, source);
  auto e = read_estimator<M, L1, L2>(r, model);
  r.expect_end();
  return e;
}

namespace estimation_io_detail {
inline void write_all(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  io_detail::File f;
  f.open_write("model file", path);
  io_detail::write_bytes("model file", path, f, bytes.data(), bytes.size());
  f.close("model file", path);
}
}  // namespace estimation_io_detail

template <KinematicModel M, class Learner>
void save_cascade(const std::filesystem::path& path, const M& model, const Cascade<M, Learner>& c) {
  estimation_io_detail::write_all(path, encode_cascade(model, c));
}
template <KinematicModel M, class Learner>
Cascade<M, Learner> load_cascade(const std::filesystem::path& path, const M& model) {
  return decode_cascade<M, Learner>(estimation_io_detail::read_bytes(path), estimation_io_detail::source_of(path), model);
}
template <KinematicModel M, class Learner>
void save_metric(const std::filesystem::path& path, const M& model, const LearnedMetric<M, Learner>& m) {
  estimation_io_detail::write_all(path, encode_metric(model, m));
}
template <KinematicModel M, class Learner>
LearnedMetric<M, Learner> load_metric(const std::filesystem::path& path, const M& model) {
  return decode_metric<M, Learner>(estimation_io_detail::read_bytes(path), estimation_io_detail::source_of(path), model);
}
template <KinematicModel M, class L1, class L2>
void save_estimator(const std::filesystem::path& path, const PoseEstimator<M, L1, L2>& e) {
  estimation_io_detail::write_all(path, encode_estimator(e));
}
template <KinematicModel M, class L1, class L2>
PoseEstimator<M, L1, L2> load_estimator(const std::filesystem::path& path, const M& model) {
  return decode_estimator<M, L1, L2>(estimation_io_detail::read_bytes(path), estimation_io_detail::source_of(path),
                                     model);
}

// --- Inspecting a file before choosing the types -----------------------------------------------------

/// What a model file holds, read without knowing its skeleton or learner types (e.g. by liex-estimate
/// to choose them). The container is fully validated (magic, version, checksum).
struct ModelFileInfo {
  std::string kind;                 ///< "cascade", "metric", "estimator", "forest-regressor", …
  std::string skeleton;             ///< the skeleton identity ("" for skeleton-free learner files)
  std::string skeleton_name;        ///< its name part ("mouse")
  std::string cascade_learner;      ///< learner kind of a cascade or an estimator's cascade
  std::string metric_learner;       ///< learner kind of a metric or an estimator's metric
  double skeleton_scale = std::numeric_limits<double>::quiet_NaN();  ///< estimators only
};

inline ModelFileInfo inspect_model(std::span<const std::uint8_t> bytes, const std::string& source) {
  const ModelContainer c = decode_model(bytes, source);
  ModelFileInfo info;
  info.kind = c.kind;
  info.skeleton = c.skeleton;
  info.skeleton_name = std::string(skeleton_name_of_identity(c.skeleton));
  ByteReader r(c.payload, source);
  if (c.kind == kEstimatorModelKind) {
    info.skeleton_scale = r.get<double>("skeleton scale");
    if (!(std::isfinite(info.skeleton_scale) && info.skeleton_scale > 0))
      r.fail("skeleton scale " + std::to_string(info.skeleton_scale) + " is not finite and > 0");
    info.cascade_learner = r.get_string("learner kind");
    info.metric_learner = r.get_string("learner kind");
  } else if (c.kind == kCascadeModelKind) {
    info.cascade_learner = r.get_string("learner kind");
  } else if (c.kind == kMetricModelKind) {
    info.metric_learner = r.get_string("learner kind");
  }
  return info;
}
inline ModelFileInfo inspect_model_file(const std::filesystem::path& path) {
  return inspect_model(estimation_io_detail::read_bytes(path), estimation_io_detail::source_of(path));
}

}  // namespace liex
