// A long synthetic fish recording: one fish performing a random succession of the nine actions
// (fish_actions.hpp), with smooth transitions and a ground-truth label per frame, for evaluating
// continuous labelling (continuous.hpp). The fish stays in the tank (fish_tank.hpp) all the time.
//
// Segments: the action is drawn uniformly from the nine classes, its length from the class's
// length range (fish_action_length_range), until the recording is `frames` long (the last segment
// is clipped). Consecutive segments are blended across every boundary b over frames [b − h, b + h)
// (h = `blend`, at most half of either neighbour): control(k) = (1 − s)·A(min(k, b − 1)) +
// s·B(max(k, b)), s = smoothstep((k − b + h + ½) / 2h), i.e. each segment's first / last value held
// and cross-faded, so speed, heading rate, pitch, recoil and the spine bends change continuously.
// The fish keeps its position and heading from one action to the next; tracking noise is added at
// the end as for the sequence set. Frame k's label is the action of the segment containing k.
//
// Staying in the tank. The recording is planned segment by segment from the state the fish is in
// (unlike the action sequences, whose start heading and place are free): a drawn segment, blended
// into what precedes it, is accepted only if (1) every joint of every one of its frames stays in the
// tank and (2) — unless it ends the recording — the fish ends it with room to turn round: its
// turning centre (`pivot`, the centre of mass) is at least the farther body end's distance from
// each side wall, also `lookahead` body lengths further along its heading, and the head a quarter
// body length from the surface and the bottom. Dives and surfacings get their pitch scaled to the
// water column below / above the fish (fit_pitch_to_tank). A rejected draw is redrawn with new
// parameters and length (`draws_per_action` times); then the fish turns away instead (J-, R- or
// C-turn, `actions_per_segment` − 1 more actions); if nothing fits, the draw that left the tank
// least is kept and counted (FishRecording::misfits). So the fish turns where a wall is in the way
// and swims no further than the tank allows: near the walls turns are more frequent, and the
// recorded class frequencies differ from the uniform draw (docs/actions.md §11).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "liex/action/fish_actions.hpp"
#include "liex/action/fish_motion.hpp"
#include "liex/action/fish_tank.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/util/random.hpp"

namespace liex {

struct FishRecordingOptions {
  int frames = 3000;        ///< 60 s at 50 FPS
  int fish = 6;             ///< 1-based id (fish_individuals()); default a test fish
  std::uint64_t seed = 1;
  int blend = 3;            ///< transition half-width (frames)
  bool noisy = true;
  FishTrackingNoise noise;
  FishTank tank;            ///< the fish stays in it (see the header comment)
  double pivot = fish_turning_pivot;  ///< turning centre, body lengths behind the head (integrate_fish_motion)
  double lookahead = 0.5;       ///< body lengths ahead that must leave room to turn (header comment)
  int draws_per_action = 16;    ///< draws of one action before another action is drawn
  int actions_per_segment = 16; ///< actions tried per segment before the least-bad draw is kept
};

struct FishRecordingSegment {
  int start = 0, frames = 0;
  FishAction action = FishAction::scoot;
};

struct FishRecording {
  PoseTrack<FishSkeleton> track;  ///< noisy (what a tracker would report)
  PoseTrack<FishSkeleton> truth;
  std::vector<int> labels;        ///< per frame, class index (FishAction order)
  std::vector<FishRecordingSegment> segments;
  int rejected_draws = 0;         ///< drawn segments that would have left the tank or cornered the fish
  int misfits = 0;                ///< segments kept although no draw fitted (0 in a good recording)
};

namespace fish_recording_detail {

/// Frames [first, first + count) of `o` as controls of their own.
inline FishControls slice(const FishControls& o, int first, int count) {
  FishControls c;
  c.append(o, first, count);
  return c;
}

/// Writes the blend of boundary `b` (half-width h) into `out`, from the unblended `raw` (same indexing).
inline void blend_boundary(FishControls& out, const FishControls& raw, int b, int h) {
  for (int k = b - h; k < b + h; ++k) {
    const double x = (k - b + h + 0.5) / (2.0 * h);
    const double w = x * x * (3.0 - 2.0 * x);
    const auto ka = static_cast<std::size_t>(std::min(k, b - 1)), kb = static_cast<std::size_t>(std::max(k, b));
    const auto i = static_cast<std::size_t>(k);
    out.advance[i] = (1 - w) * raw.advance[ka] + w * raw.advance[kb];
    out.turn[i] = (1 - w) * raw.turn[ka] + w * raw.turn[kb];
    out.pitch[i] = (1 - w) * raw.pitch[ka] + w * raw.pitch[kb];
    out.recoil[i] = (1 - w) * raw.recoil[ka] + w * raw.recoil[kb];
    for (int j = 1; j <= fish_spine_joints; ++j)
      out.bend_at(k, j) = (1 - w) * raw.bend_at(static_cast<int>(ka), j) + w * raw.bend_at(static_cast<int>(kb), j);
  }
}

/// Whether a fish of skeleton scale `scale` (30 mm × scale long) in state `s` can still turn round
/// in `tank`: its turning centre has room all round for the farther end of the body, also after
/// swimming `lookahead` body lengths further along its heading, and the head is a quarter body
/// length from the surface and the bottom.
inline bool room_to_turn(const FishState& s, double scale, double pivot, const FishTank& tank, double lookahead) {
  const double body = 30.0 * scale;
  const Eigen::Vector3d c = fish_turning_centre(s, scale, pivot);
  const double w = tank.half_width - std::max(pivot, 1.0 - pivot) * body;
  const Eigen::Vector2d ahead = c.head<2>() + lookahead * body * Eigen::Vector2d(std::sin(s.heading), -std::cos(s.heading));
  return std::abs(c.x()) <= w && std::abs(c.y()) <= w && std::abs(ahead.x()) <= w && std::abs(ahead.y()) <= w &&
         s.position.z() >= tank.z_low() + 0.25 * body && s.position.z() <= tank.z_high() - 0.25 * body;
}

}  // namespace fish_recording_detail

inline FishRecording generate_fish_recording(const FishRecordingOptions& o = {}) {
  namespace d = fish_recording_detail;
  if (o.frames < 7) throw std::invalid_argument("generate_fish_recording: a recording needs at least 7 frames");
  if (o.fish < 1 || o.fish > 7) throw std::invalid_argument("generate_fish_recording: fish must be 1..7");
  if (o.blend < 0) throw std::invalid_argument("generate_fish_recording: blend must be ≥ 0");
  const FishIndividual fish = fish_individuals()[static_cast<std::size_t>(o.fish - 1)];
  const double body = 30.0 * fish.scale;
  const FishTank& tank = o.tank;
  if (!(o.pivot >= 0.0 && o.pivot <= 1.0) || !(o.lookahead >= 0.0))
    throw std::invalid_argument("generate_fish_recording: pivot must be in [0, 1] and lookahead ≥ 0 (body lengths)");
  if (tank.half_width <= std::max(o.pivot, 1.0 - o.pivot) * body || tank.z_high() - tank.z_low() <= 0.5 * body)
    throw std::invalid_argument("generate_fish_recording: the tank is too small for the fish to turn round in");
  Rng rng = make_stream(o.seed, 0x7265636fULL);
  FishRecording rec;

  // The start: heading uniform, the turning centre uniform where the fish can turn round.
  FishState start;
  {
    const double w = tank.half_width - std::max(o.pivot, 1.0 - o.pivot) * body;
    start.heading = uniform(rng, -fish_detail::pi, fish_detail::pi);
    const Eigen::Vector3d c(uniform(rng, -w, w), uniform(rng, -w, w),
                            uniform(rng, tank.z_low() + 0.25 * body, tank.z_high() - 0.25 * body));
    start.position = c - SO3d::rot_z(start.heading) * Eigen::Vector3d(0.0, o.pivot * body, 0.0);
  }
  // cat: the segments' own controls; out: blended. Frames before `fixed` are final (a later
  // boundary's blend reaches back at most `blend` frames); `at_fixed` is the state there. The truth
  // is assembled from the checked pieces, so it is exactly what was checked.
  FishControls cat, out;
  int fixed = 0;
  FishState at_fixed = start;
  struct Draw {
    FishControls raw, pend;  // unblended / blended controls of frames [fixed, end)
    PoseTrack<FishSkeleton> track;
    FishAction action = FishAction::freeze;
    double badness = std::numeric_limits<double>::infinity();
  };
  while (cat.size() < o.frames) {
    const int left = o.frames - cat.size();
    const int b = cat.size();
    const int prev = rec.segments.empty() ? 0 : rec.segments.back().frames;
    FishState here = at_fixed;  // the state at b, before the blend of the new boundary
    if (b > fixed) integrate_fish_motion(d::slice(out, fixed, b - fixed), at_fixed, fish.scale, &here, o.pivot);
    Draw best;
    bool found = false;
    for (int a = 0; a < std::max(1, o.actions_per_segment) && !found; ++a) {
      // The first action is drawn from all nine; when it cannot be fitted, the fish turns away.
      static constexpr std::array<FishAction, 3> turns{FishAction::j_turn, FishAction::r_turn, FishAction::c_turn};
      const FishAction action = a == 0 ? static_cast<FishAction>(uniform_index(rng, fish_action_count))
                                       : turns[uniform_index(rng, turns.size())];
      const auto [lo, hi] = fish_action_length_range(action);
      for (int t = 0; t < std::max(1, o.draws_per_action) && !found; ++t) {
        const int len = lo + static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(hi - lo + 1)));
        FishControls c = fish_action_controls(action, fish, len, rng);
        const int take = std::min(len, left);
        c.truncate(take);
        fit_pitch_to_tank(c, fish.scale, tank, here.position.z(), o.pivot);
        Draw draw{d::slice(cat, fixed, b - fixed), d::slice(out, fixed, b - fixed), {}, action, 0.0};
        draw.raw.append(c, 0, take);
        draw.pend.append(c, 0, take);
        const int h = std::min({o.blend, prev / 2, take / 2});
        if (h > 0) d::blend_boundary(draw.pend, draw.raw, b - fixed, h);
        FishState end;
        draw.track = integrate_fish_motion(draw.pend, at_fixed, fish.scale, &end, o.pivot);
        const TankOverflow ov = tank_overflow(draw.track, tank);
        const bool turnable = take == left || d::room_to_turn(end, fish.scale, o.pivot, tank, o.lookahead);
        found = ov.frames_outside == 0 && turnable;
        if (!found) ++rec.rejected_draws;
        draw.badness = ov.max_mm + (turnable ? 0.0 : 1e-3);
        if (found || draw.badness < best.badness) best = std::move(draw);
      }
    }
    if (!found) ++rec.misfits;
    rec.segments.push_back({b, best.pend.size() - (b - fixed), best.action});
    cat.truncate(fixed);
    out.truncate(fixed);
    cat.append(best.raw, 0, best.raw.size());
    out.append(best.pend, 0, best.pend.size());
    rec.truth.params.resize(static_cast<std::size_t>(fixed));
    rec.truth.scales.resize(static_cast<std::size_t>(fixed));
    rec.truth.params.insert(rec.truth.params.end(), best.track.params.begin(), best.track.params.end());
    rec.truth.scales.insert(rec.truth.scales.end(), best.track.scales.begin(), best.track.scales.end());
    const int next_fixed = std::max(fixed, cat.size() - o.blend);
    if (next_fixed > fixed)
      integrate_fish_motion(d::slice(out, fixed, next_fixed - fixed), at_fixed, fish.scale, &at_fixed, o.pivot);
    fixed = next_fixed;
  }
  rec.truth.times.resize(rec.truth.params.size());
  for (std::size_t k = 0; k < rec.truth.times.size(); ++k) rec.truth.times[k] = static_cast<double>(k);
  rec.track = rec.truth;
  if (o.noisy) apply_tracking_noise(rec.track, o.noise, rng);
  rec.labels.resize(static_cast<std::size_t>(o.frames));
  for (const auto& s : rec.segments)
    for (int k = s.start; k < s.start + s.frames; ++k) rec.labels[static_cast<std::size_t>(k)] = static_cast<int>(s.action);
  return rec;
}

}  // namespace liex
