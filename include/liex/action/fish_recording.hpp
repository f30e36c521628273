// A long synthetic fish recording: one fish performing a random succession of the nine actions
// (fish_actions.hpp), with smooth transitions and a ground-truth label per frame, for evaluating
// continuous labelling (continuous.hpp).
//
// Segments: the action is drawn uniformly from the nine classes, its length from the class's
// length range (fish_action_length_range), until the recording is `frames` long (the last segment
// is clipped). The segments' controls are concatenated and then blended across every boundary b
// over frames [b − h, b + h) (h = `blend`, at most half of either neighbour): control(k) =
// (1 − s)·A(min(k, b − 1)) + s·B(max(k, b)), s = smoothstep((k − b + h + ½) / 2h), i.e. each
// segment's first / last value held and cross-faded, so speed, heading rate, pitch, recoil and the
// spine bends change continuously. The whole recording is integrated from one tank state (the
// fish keeps its position and heading from one action to the next), then tracking noise is added
// as for the sequence set. Frame k's label is the action of the segment containing k.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "liex/action/fish_actions.hpp"
#include "liex/action/fish_motion.hpp"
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
};

inline FishRecording generate_fish_recording(const FishRecordingOptions& o = {}) {
  if (o.frames < 7) throw std::invalid_argument("generate_fish_recording: a recording needs at least 7 frames");
  if (o.fish < 1 || o.fish > 7) throw std::invalid_argument("generate_fish_recording: fish must be 1..7");
  if (o.blend < 0) throw std::invalid_argument("generate_fish_recording: blend must be ≥ 0");
  const FishIndividual fish = fish_individuals()[static_cast<std::size_t>(o.fish - 1)];
  Rng rng = make_stream(o.seed, 0x7265636fULL);
  FishRecording rec;
  FishControls cat;
  while (cat.size() < o.frames) {
    const auto action = static_cast<FishAction>(uniform_index(rng, fish_action_count));
    const auto [lo, hi] = fish_action_length_range(action);
    const int len = lo + static_cast<int>(uniform_index(rng, static_cast<std::uint64_t>(hi - lo + 1)));
    const FishControls c = fish_action_controls(action, fish, len, rng);
    const int take = std::min(len, o.frames - cat.size());
    rec.segments.push_back({cat.size(), take, action});
    cat.append(c, 0, take);
  }
  FishControls out = cat;
  for (std::size_t s = 1; s < rec.segments.size(); ++s) {
    const FishRecordingSegment& a = rec.segments[s - 1];
    const FishRecordingSegment& b = rec.segments[s];
    const int h = std::min({o.blend, a.frames / 2, b.frames / 2});
    if (h == 0) continue;
    const int bd = b.start;
    for (int k = bd - h; k < bd + h; ++k) {
      const double x = (k - bd + h + 0.5) / (2.0 * h);
      const double w = x * x * (3.0 - 2.0 * x);
      const auto ka = static_cast<std::size_t>(std::min(k, bd - 1)), kb = static_cast<std::size_t>(std::max(k, bd));
      const auto i = static_cast<std::size_t>(k);
      out.advance[i] = (1 - w) * cat.advance[ka] + w * cat.advance[kb];
      out.turn[i] = (1 - w) * cat.turn[ka] + w * cat.turn[kb];
      out.pitch[i] = (1 - w) * cat.pitch[ka] + w * cat.pitch[kb];
      out.recoil[i] = (1 - w) * cat.recoil[ka] + w * cat.recoil[kb];
      for (int j = 1; j <= fish_spine_joints; ++j)
        out.bend_at(k, j) = (1 - w) * cat.bend_at(static_cast<int>(ka), j) + w * cat.bend_at(static_cast<int>(kb), j);
    }
  }
  rec.truth = integrate_fish_motion(out, random_tank_state(rng), fish.scale);
  rec.track = rec.truth;
  if (o.noisy) apply_tracking_noise(rec.track, o.noise, rng);
  rec.labels.resize(static_cast<std::size_t>(o.frames));
  for (const auto& s : rec.segments)
    for (int k = s.start; k < s.start + s.frames; ++k) rec.labels[static_cast<std::size_t>(k)] = static_cast<int>(s.action);
  return rec;
}

}  // namespace liex
