// The synthetic fish action dataset: the paper's nine zebrafish actions (SPEC §8; paper §"Our Fish
// Dataset") generated as PoseTrack<FishSkeleton> sequences for seven individual fish.
//
//   FishAction / fish_action_name      the nine classes, in the paper's order
//   fish_individuals()                 the seven fish (size, speed, tail-beat, turning style)
//   fish_action_controls(a, fish, n)   one action of n frames as per-frame controls (fish_motion.hpp)
//   generate_fish_actions(options)     the data set: 426 training / 173 test sequences of 7–135
//                                      frames; training fish 1–5, test fish 6–7 (subject-disjoint)
//
// Each class's generative model is written from its definition (docs/actions.md §10 lists the
// ranges); neighbouring turn classes overlap in turn angle and bend amplitude as real ones do.
// Every sequence stays in the tank (fish_tank.hpp: the field of view and the water column): its
// pitch is scaled down where its vertical travel would not fit, and it is placed (heading,
// position) uniformly among the placements that keep every joint inside.
// Every sequence draws from its own random stream make_stream(seed, index), so the set is the same
// for any thread count and any subset is reproducible on its own. Ground-truth tracks are kept next
// to the noisy ones: the full-pipeline mode (render each frame, estimate with a trained fish model)
// plugs in through FishActionOptions::estimate.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "liex/action/feature_set.hpp"
#include "liex/action/fish_motion.hpp"
#include "liex/action/fish_tank.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/util/random.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex {

enum class FishAction { scoot, j_turn, c_turn, r_turn, surface, dive, zigzag, thrash, freeze };
inline constexpr int fish_action_count = 9;

inline std::string_view fish_action_name(FishAction a) {
  constexpr std::array<std::string_view, fish_action_count> names{"scoot",   "J-turn", "C-turn", "R-turn", "surface",
                                                                  "dive",    "zigzag", "thrash", "freeze"};
  return names[static_cast<std::size_t>(a)];
}
inline std::vector<std::string> fish_action_names() {
  std::vector<std::string> v;
  for (int a = 0; a < fish_action_count; ++a) v.emplace_back(fish_action_name(static_cast<FishAction>(a)));
  return v;
}

/// Frame-count range of each class at 50 FPS (C-turns are fast escapes, surfacing / freezing slow).
inline std::array<int, 2> fish_action_length_range(FishAction a) {
  switch (a) {
    case FishAction::scoot: return {15, 80};
    case FishAction::j_turn: return {12, 50};
    case FishAction::c_turn: return {7, 30};
    case FishAction::r_turn: return {20, 70};
    case FishAction::surface: return {30, 135};
    case FishAction::dive: return {30, 135};
    case FishAction::zigzag: return {25, 100};
    case FishAction::thrash: return {30, 120};
    case FishAction::freeze: return {30, 135};
  }
  return {7, 135};
}

/// One individual fish: its size and how it swims (multipliers of the class ranges).
struct FishIndividual {
  int id = 1;
  double scale = 1.0;       ///< skeleton scale (1 = 30 mm head to tail tip)
  double speed = 1.0;       ///< swimming-speed factor
  double beat_hz = 5.0;     ///< preferred tail-beat frequency (Hz)
  double amplitude = 1.0;   ///< tail-beat amplitude factor
  double bend_gain = 1.0;   ///< turning bend amplitude factor
  double bend_shift = 0.0;  ///< where it bends: + toward the tail, − toward the head (joints)
  double left_bias = 0.5;   ///< probability that a turn goes left (counter-clockwise seen from above)
};

/// The seven fish of the set (different sizes, genders and styles; paper: "7 different adult
/// zebrafish of different genders and sizes"). Fish 1–5 train, 6–7 test.
inline std::array<FishIndividual, 7> fish_individuals() {
  return {{{1, 1.00, 1.00, 5.0, 1.00, 1.00, 0.0, 0.50},
           {2, 0.88, 1.15, 6.0, 0.90, 1.05, -1.0, 0.60},
           {3, 1.12, 0.85, 4.2, 1.10, 0.92, 1.0, 0.45},
           {4, 0.95, 1.05, 5.5, 1.05, 1.10, 0.5, 0.40},
           {5, 1.05, 0.95, 4.6, 0.95, 0.95, -0.5, 0.55},
           {6, 0.92, 1.10, 5.8, 1.00, 1.05, 1.5, 0.65},
           {7, 1.10, 0.90, 4.4, 1.10, 0.90, -1.5, 0.35}}};
}
inline std::vector<std::string> fish_train_subjects() { return {"1", "2", "3", "4", "5"}; }
inline std::vector<std::string> fish_test_subjects() { return {"6", "7"}; }

namespace fish_detail {

inline constexpr double pi = std::numbers::pi;
inline double deg(double d) { return d * pi / 180.0; }
inline double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
inline double bump(double u) { return std::sin(pi * std::clamp(u, 0.0, 1.0)); }

/// Normalised Gaussian bend profile over the spine joints 1…19 (sum 1).
inline std::array<double, fish_spine_joints> bend_profile(double centre, double width) {
  std::array<double, fish_spine_joints> w{};
  double sum = 0.0;
  for (int j = 1; j <= fish_spine_joints; ++j) {
    const double d = (j - centre) / width;
    w[static_cast<std::size_t>(j - 1)] = std::exp(-0.5 * d * d);
    sum += w[static_cast<std::size_t>(j - 1)];
  }
  for (double& x : w) x /= sum;
  return w;
}

/// Shared state of one action being written into controls.
struct Writer {
  FishControls& c;
  const FishIndividual& fish;
  int n;
  double body_mm, hz, phase, lambda;

  double t(int k) const { return k / fish_fps; }
  double u(int k) const { return n > 1 ? static_cast<double>(k) / (n - 1) : 0.0; }
  /// Travelling wave of tail amplitude `amp` (rad at the last joint) and the matching head recoil.
  void wave(int k, double amp, double freq, double recoil_gain = 0.25) {
    const double w = 2.0 * pi * freq * t(k) + phase;
    for (int j = 1; j <= fish_spine_joints; ++j) {
      const double env = 0.15 + 0.85 * std::pow(j / 19.0, 1.5);
      c.bend_at(k, j) += amp * env * std::sin(w - 2.0 * pi * j / (19.0 * lambda));
    }
    c.recoil[static_cast<std::size_t>(k)] += recoil_gain * amp * std::sin(w + 0.5 * pi);
  }
  /// Bend of total angle `total` (rad; > 0 curves the body to the left) with profile w.
  void bend(int k, double total, const std::array<double, fish_spine_joints>& w) {
    for (int j = 1; j <= fish_spine_joints; ++j) c.bend_at(k, j) -= total * w[static_cast<std::size_t>(j - 1)];
  }
  void speed(int k, double bl_per_s) { c.advance[static_cast<std::size_t>(k)] += bl_per_s * body_mm / fish_fps; }
};

}  // namespace fish_detail

/// One action of `frames` frames by `fish` as controls (the generative model of each class; see
/// docs/actions.md §10). Heading and position are relative: integrate_fish_motion places them.
inline FishControls fish_action_controls(FishAction action, const FishIndividual& fish, int frames, Rng& rng) {
  using namespace fish_detail;
  if (frames < 2) throw std::invalid_argument("fish_action_controls: an action needs at least 2 frames");
  FishControls c;
  c.resize(frames);
  const double dir = uniform01(rng) < fish.left_bias ? 1.0 : -1.0;
  Writer w{c, fish, frames, 30.0 * fish.scale, fish.beat_hz * uniform(rng, 0.85, 1.15), uniform(rng, -pi, pi),
           uniform(rng, 0.8, 1.1)};
  auto heading_profile = [&](double total, double u0, double u1) {  // smooth heading change over [u0, u1]
    double prev = 0.0;
    for (int k = 0; k < frames; ++k) {
      const double h = total * smoothstep((w.u(k) - u0) / std::max(1e-6, u1 - u0));
      c.turn[static_cast<std::size_t>(k)] += h - prev;
      prev = h;
    }
  };
  const double sh = fish.bend_shift;
  switch (action) {
    case FishAction::scoot: {  // straight swimming: gentle drift of the heading, steady wave
      const double turn = dir * deg(uniform(rng, 0.0, 25.0));
      const double v = uniform(rng, 1.0, 3.0) * fish.speed, amp = uniform(rng, 0.10, 0.22) * fish.amplitude;
      const double f = w.hz * uniform(rng, 0.9, 1.3);
      heading_profile(turn, 0.0, 1.0);
      const auto prof = bend_profile(10.0 + sh, 6.0);
      for (int k = 0; k < frames; ++k) {
        w.wave(k, amp, f);
        w.bend(k, 0.5 * turn * fish.bend_gain, prof);
        w.speed(k, v * (0.85 + 0.15 * smoothstep(2.0 * w.u(k))));
      }
      break;
    }
    case FishAction::j_turn: {  // fine reorientation: 30°–60° bend at the tail, slow
      const double turn = dir * deg(uniform(rng, 15.0, 60.0));
      const double total = dir * deg(uniform(rng, 30.0, 60.0)) * fish.bend_gain;
      const double v = uniform(rng, 0.2, 0.8) * fish.speed, amp = uniform(rng, 0.03, 0.10) * fish.amplitude;
      const double peak = uniform(rng, 0.35, 0.6);
      heading_profile(turn, 0.1, peak + 0.2);
      const auto prof = bend_profile(14.0 + sh, 3.0);
      for (int k = 0; k < frames; ++k) {
        const double u = w.u(k);
        const double b = u < peak ? smoothstep(u / peak) : 1.0 - smoothstep((u - peak) / (1.0 - peak));
        w.wave(k, amp, w.hz);
        w.bend(k, total * b, prof);
        w.speed(k, v);
      }
      break;
    }
    case FishAction::r_turn: {  // routine turn > 60°: mid-body bend, keeps swimming
      const double turn = dir * deg(uniform(rng, 50.0, 130.0));
      const double total = dir * deg(uniform(rng, 40.0, 110.0)) * fish.bend_gain;
      const double v = uniform(rng, 0.8, 2.0) * fish.speed, amp = uniform(rng, 0.08, 0.18) * fish.amplitude;
      heading_profile(turn, 0.1, 0.9);
      const auto prof = bend_profile(9.0 + sh, 5.0);
      for (int k = 0; k < frames; ++k) {
        w.wave(k, amp, w.hz);
        w.bend(k, total * bump((w.u(k) - 0.05) / 0.9), prof);
        w.speed(k, v);
      }
      break;
    }
    case FishAction::c_turn: {  // C-shape escape: whole-body bend, ≈180° turn, then a burst
      const double turn = dir * deg(uniform(rng, 120.0, 200.0));
      const double total = dir * deg(uniform(rng, 100.0, 180.0)) * fish.bend_gain;
      const double stage = uniform(rng, 0.3, 0.45);
      const double burst = uniform(rng, 3.0, 6.0) * fish.speed, amp = uniform(rng, 0.15, 0.3) * fish.amplitude;
      const auto prof = bend_profile(10.0 + 0.5 * sh, 8.0);
      double prev = 0.0;
      for (int k = 0; k < frames; ++k) {
        const double u = w.u(k);
        const double h = u < stage ? 0.75 * turn * smoothstep(u / stage)
                                   : turn * (0.75 + 0.25 * smoothstep((u - stage) / (1.0 - stage)));
        c.turn[static_cast<std::size_t>(k)] += h - prev;
        prev = h;
        if (u < stage) {
          w.bend(k, total * smoothstep(u / stage), prof);
          w.speed(k, 0.5 * fish.speed);
        } else {
          const double r = (u - stage) / (1.0 - stage);
          w.bend(k, total * (1.0 - smoothstep(2.0 * r)) - 0.3 * total * bump(2.0 * r - 0.5), prof);
          w.wave(k, amp * smoothstep(3.0 * r), 1.5 * w.hz);
          w.speed(k, burst * (1.0 - 0.5 * r));
        }
      }
      break;
    }
    case FishAction::surface:
    case FishAction::dive: {  // pitch the head up (surface) or down (dive) and swim along it
      const double sign = action == FishAction::surface ? 1.0 : -1.0;
      const double alpha = sign * deg(uniform(rng, 20.0, 50.0));
      const double turn = dir * deg(uniform(rng, 0.0, 30.0));
      const double v = (action == FishAction::surface ? uniform(rng, 0.5, 1.5) : uniform(rng, 0.6, 1.8)) * fish.speed;
      const double amp = uniform(rng, 0.06, 0.15) * fish.amplitude;
      const double rise = uniform(rng, 0.2, 0.4), level = uniform(rng, 0.7, 0.9);
      heading_profile(turn, 0.0, 1.0);
      for (int k = 0; k < frames; ++k) {
        const double u = w.u(k);
        c.pitch[static_cast<std::size_t>(k)] =
            alpha * smoothstep(u / rise) * (1.0 - 0.7 * smoothstep((u - level) / (1.0 - level)));
        w.wave(k, amp, w.hz);
        w.speed(k, v);
      }
      break;
    }
    case FishAction::zigzag: {  // erratic darts: quick alternating turns with bursts, glides between
      const int darts = std::clamp(frames / 12, 2, 4) + static_cast<int>(uniform_index(rng, 2));
      std::vector<int> start(static_cast<std::size_t>(darts));
      std::vector<double> angle(static_cast<std::size_t>(darts)), len(angle);
      for (int d = 0; d < darts; ++d) {
        start[static_cast<std::size_t>(d)] = static_cast<int>(std::lround((d + uniform(rng, 0.1, 0.4)) * frames / darts));
        angle[static_cast<std::size_t>(d)] = (d % 2 == 0 ? dir : -dir) * deg(uniform(rng, 30.0, 80.0));
        len[static_cast<std::size_t>(d)] = uniform(rng, 3.0, 5.0);
      }
      const double glide = uniform(rng, 0.5, 1.0) * fish.speed, dart_v = uniform(rng, 3.0, 5.0) * fish.speed;
      const auto prof = bend_profile(9.0 + sh, 5.0);
      for (int k = 0; k < frames; ++k) {
        double v = glide;
        for (int d = 0; d < darts; ++d) {
          const auto i = static_cast<std::size_t>(d);
          const double x = (k - start[i]) / len[i];
          if (x >= 0.0 && x <= 1.0) {
            c.turn[static_cast<std::size_t>(k)] += angle[i] * (smoothstep(x) - smoothstep(x - 1.0 / len[i]));
            w.bend(k, 0.9 * angle[i] * fish.bend_gain * bump(x), prof);
          }
          if (x >= 0.0 && x <= 2.5) v = std::max(v, dart_v * (1.0 - 0.4 * x));
        }
        w.wave(k, 0.08 * fish.amplitude, 1.3 * w.hz);
        w.speed(k, v);
      }
      break;
    }
    case FishAction::thrash: {  // forceful tail beats against a wall: large wave, little progress
      const double amp = uniform(rng, 0.25, 0.40) * fish.amplitude, f = w.hz * uniform(rng, 1.4, 2.0);
      const double v = uniform(rng, 0.05, 0.3) * fish.speed, turn = dir * deg(uniform(rng, 0.0, 20.0));
      heading_profile(turn, 0.0, 1.0);
      for (int k = 0; k < frames; ++k) {
        w.wave(k, amp, f, uniform(rng, 0.3, 0.45));
        w.speed(k, v + 0.3 * std::sin(2.0 * pi * f * w.t(k) + w.phase));
      }
      break;
    }
    case FishAction::freeze: {  // no movement: a still body, a slight drift
      const double total = deg(uniform(rng, -20.0, 20.0));
      const double drift = uniform(rng, 0.0, 0.03), tilt = deg(uniform(rng, -5.0, 5.0));
      heading_profile(deg(uniform(rng, -5.0, 5.0)), 0.0, 1.0);
      const auto prof = bend_profile(uniform(rng, 6.0, 14.0), 5.0);
      for (int k = 0; k < frames; ++k) {
        w.bend(k, total, prof);
        w.speed(k, drift);
        c.pitch[static_cast<std::size_t>(k)] = tilt;
      }
      break;
    }
  }
  return c;
}

struct FishActionOptions {
  std::uint64_t seed = 1;
  int n_train = 426;           ///< paper: 426 training sequences (fish 1–5) …
  int n_test = 173;            ///< … and 173 test sequences (fish 6–7)
  int max_frames = 135;        ///< longer draws are clipped (tests use short sequences)
  bool pin_extremes = true;    ///< the first C-turn has 7 frames and the first surface max_frames
  bool noisy = true;           ///< false: the ground-truth poses themselves
  FishTrackingNoise noise;
  FishTank tank;               ///< every joint of every frame stays in it (fish_tank.hpp)
  double pivot = fish_turning_pivot;  ///< turning centre, body lengths behind the head (integrate_fish_motion)
  int threads = 0;
  /// The full-pipeline hook: when set, each test and training track is `estimate(truth, seed)`
  /// (e.g. render every frame and run the fish estimator / tracker) instead of truth + noise.
  std::function<PoseTrack<FishSkeleton>(const PoseTrack<FishSkeleton>&, std::uint64_t)> estimate;
};

struct FishActionSet {
  std::vector<ActionSample> samples;              ///< id "fishF_<class>_NNN", label, subject "F"
  std::vector<PoseTrack<FishSkeleton>> tracks;    ///< what the classifier sees (noisy or estimated)
  std::vector<PoseTrack<FishSkeleton>> truth;     ///< the ground-truth poses
  std::vector<FishAction> actions;
  std::vector<std::uint64_t> estimate_seeds;      ///< the seed each track was given to `estimate`
  int n_train = 0;                                ///< samples [0, n_train) are training sequences
  std::vector<std::string> train_subjects = fish_train_subjects();
};

/// How many sequences fish `f` (0-based within its split) of class `a` gets when a split of
/// `fishes` fish holds `total` sequences: an even share, the remainder spread over a fixed
/// permutation of the (class, fish) cells.
inline int fish_cell_count(int total, int fishes, int a, int f) {
  const int cells = fish_action_count * fishes;
  const int base = total / cells, extra = total % cells;
  const int cell = a * fishes + f;
  return base + (((cell * 17 + 5) % cells) < extra ? 1 : 0);
}

/// The data set (see the header comment). Training sequences first (fish 1–5), then test (6–7);
/// within a split ordered by class, then fish.
inline FishActionSet generate_fish_actions(const FishActionOptions& o = {}) {
  if (o.n_train < 0 || o.n_test < 0 || o.max_frames < 7)
    throw std::invalid_argument("generate_fish_actions: negative set sizes or max_frames < 7");
  if (!(o.pivot >= 0.0 && o.pivot <= 1.0))
    throw std::invalid_argument("generate_fish_actions: pivot must be in [0, 1] (body lengths behind the head)");
  const auto fishes = fish_individuals();
  struct Job {
    FishAction action;
    int fish;  // index into fishes
    int frames;
  };
  std::vector<Job> jobs;
  FishActionSet set;
  bool pinned_short = false, pinned_long = false;
  for (int split = 0; split < 2; ++split) {
    const int first = split == 0 ? 0 : 5, count = split == 0 ? 5 : 2, total = split == 0 ? o.n_train : o.n_test;
    for (int a = 0; a < fish_action_count; ++a)
      for (int f = 0; f < count; ++f)
        for (int r = 0; r < fish_cell_count(total, count, a, f); ++r) {
          const auto action = static_cast<FishAction>(a);
          Rng len_rng = make_stream(mix_seed(o.seed) ^ 0x6c656e67ULL, jobs.size());
          const auto [lo, hi] = fish_action_length_range(action);
          int frames = lo + static_cast<int>(uniform_index(len_rng, static_cast<std::uint64_t>(hi - lo + 1)));
          frames = std::min(frames, o.max_frames);
          if (o.pin_extremes && action == FishAction::c_turn && !pinned_short) frames = 7, pinned_short = true;
          if (o.pin_extremes && action == FishAction::surface && !pinned_long) frames = o.max_frames, pinned_long = true;
          jobs.push_back({action, first + f, frames});
          const std::string id = "fish" + std::to_string(first + f + 1) + "_" + std::string(fish_action_name(action)) +
                                 "_" + std::to_string(r + 1);
          set.samples.push_back({id, std::string(fish_action_name(action)), std::to_string(first + f + 1)});
          set.actions.push_back(action);
        }
    if (split == 0) set.n_train = static_cast<int>(jobs.size());
  }
  const std::size_t n = jobs.size();
  set.tracks.resize(n);
  set.truth.resize(n);
  set.estimate_seeds.resize(n);
  for (std::size_t k = 0; k < n; ++k) set.estimate_seeds[k] = mix_seed(o.seed ^ mix_seed(k));
  ThreadPool pool(o.threads);
  pool.parallel_for(0, static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
    const auto k = static_cast<std::size_t>(i);
    Rng rng = make_stream(o.seed, k);
    const Job& job = jobs[k];
    const FishIndividual& fish = fishes[static_cast<std::size_t>(job.fish)];
    FishControls c = fish_action_controls(job.action, fish, job.frames, rng);
    fit_pitch_to_tank(c, fish.scale, o.tank, std::numeric_limits<double>::quiet_NaN(), o.pivot);
    set.truth[k] = integrate_fish_motion(c, place_in_tank(c, fish.scale, o.tank, rng, o.pivot), fish.scale, nullptr, o.pivot);
    if (o.estimate) {
      set.tracks[k] = o.estimate(set.truth[k], set.estimate_seeds[k]);
    } else {
      set.tracks[k] = set.truth[k];
      if (o.noisy) apply_tracking_noise(set.tracks[k], o.noise, rng);
    }
  });
  return set;
}

}  // namespace liex
