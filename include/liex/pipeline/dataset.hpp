// Rendered data sets for training and evaluating pose estimators: a list of poses (from real
// pose-sequence files fitted to the skeleton, or from a species' random pose sampler) is rendered
// with a species set-up (camera, sensor model, background), each frame is reduced to its
// object-only view, and the ground truth is kept alongside.
//
// Rendering is seeded per frame (make_stream(seed, frame)), so a data set is identical for any
// thread count; frames are rendered in parallel in contiguous blocks, one renderer per block.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <string>
#include <vector>

#include "liex/estimation/cascade.hpp"
#include "liex/estimation/object_view.hpp"
#include "liex/io/pose_sequence.hpp"
#include "liex/render/sequence_source.hpp"
#include "liex/render/setups.hpp"
#include "liex/util/thread_pool.hpp"

namespace liex::pipeline {

/// Poses to render: joint frames, parameters and scale per frame, and where each came from.
struct PoseList {
  std::vector<render::PoseSample> samples;
  std::vector<std::string> origin;  ///< e.g. "S3.txt:120" or "sampler:7"
};

/// Every `stride`-th frame (at most `max_frames`, 0 = all) of each file, fitted to the skeleton.
template <KinematicModel M>
PoseList poses_from_files(render::Species species, const M& model, const std::vector<std::filesystem::path>& files,
                          const render::SequenceOptions& options, int stride, int max_frames) {
  if (stride < 1) throw std::invalid_argument("poses_from_files: stride must be ≥ 1");
  PoseList out;
  for (const auto& path : files) {
    PoseSequence seq = read_pose_sequence(path);
    if (seq.frames == 0) throw std::runtime_error(path.string() + ": no frames");
    render::FittedSequenceSource<M> source(species, model, std::move(seq), options);
    const std::string name = path.filename().string();
    for (int f = 0; f < source.frames(); ++f) {
      // Fit every frame (warm starts follow the motion) but keep only every stride-th.
      const auto& s = source.fit(f);
      if (f % stride != 0) continue;
      out.samples.push_back(s);
      out.origin.push_back(name + ":" + std::to_string(f));
    }
  }
  if (max_frames > 0 && static_cast<int>(out.samples.size()) > max_frames) {
    // Spread the kept frames evenly over the whole list rather than keeping its start.
    PoseList thinned;
    const double step = static_cast<double>(out.samples.size()) / max_frames;
    for (int i = 0; i < max_frames; ++i) {
      const auto k = static_cast<std::size_t>(i * step);
      thinned.samples.push_back(out.samples[k]);
      thinned.origin.push_back(out.origin[k]);
    }
    out = std::move(thinned);
  }
  return out;
}

/// `count` poses from the species' random pose sampler (render/pose_sampler.hpp).
inline PoseList poses_from_sampler(const render::RenderSetup& setup, int count, std::uint64_t seed) {
  auto source = render::make_pose_source(setup);
  Rng rng(seed);
  PoseList out;
  for (int i = 0; i < count; ++i) {
    out.samples.push_back(source.sample(rng));
    out.origin.push_back("sampler:" + std::to_string(i));
  }
  return out;
}

struct DatasetOptions {
  std::uint64_t seed = 1;  ///< sensor-noise streams
  int threads = 0;
  int keep_full_frames = 0;  ///< keep the first N whole rendered frames (for overlays)
  bool quiet = true;
  std::string name = "dataset";
};

/// Rendered frames with their object views and ground truth. Views point into `crops` (a deque,
/// so they stay valid as it grows); move the data set, never copy it.
template <KinematicModel M>
struct RenderedDataset {
  std::deque<DepthImage> crops;
  std::vector<TrainingExample<M>> examples;
  std::vector<typename M::Vector3> starts;  ///< preprocessing's start point per frame (camera frame, mm)
  /// Seconds the preprocessing (make_object_view on the full rendered frame) took per frame; the
  /// methods' frames/s count it, since they start from the views.
  std::vector<double> view_seconds;
  std::vector<std::string> origin;
  std::vector<DepthImage> full_frames;      ///< the first keep_full_frames rendered frames
  int skipped = 0;                          ///< frames whose render held no object (reported, not used)

  RenderedDataset() = default;
  RenderedDataset(RenderedDataset&&) noexcept = default;
  RenderedDataset& operator=(RenderedDataset&&) noexcept = default;
  RenderedDataset(const RenderedDataset&) = delete;
  RenderedDataset& operator=(const RenderedDataset&) = delete;

  int size() const { return static_cast<int>(examples.size()); }
};

/// Renders `poses` with `setup` and extracts each frame's object view with `view_options`.
template <KinematicModel M>
RenderedDataset<M> render_dataset(const M& model, const render::RenderSetup& setup, const PoseList& poses,
                                  const ObjectViewOptions& view_options, const DatasetOptions& o) {
  const int n = static_cast<int>(poses.samples.size());
  struct Frame {
    DepthImage crop;
    DepthView view;
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    double view_seconds = 0;
    bool ok = false;
  };
  std::vector<Frame> frames(static_cast<std::size_t>(n));
  std::vector<DepthImage> full(static_cast<std::size_t>(std::min(n, std::max(0, o.keep_full_frames))));
  ThreadPool pool(o.threads);
  const int blocks = std::max(1, std::min(n, pool.size()));
  const auto t0 = std::chrono::steady_clock::now();
  pool.parallel_for(0, blocks, [&](std::ptrdiff_t b) {
    auto renderer = render::make_renderer(setup);
    DepthImage depth;
    ObjectViewWorkspace ws;
    const int begin = static_cast<int>(b * n / blocks), end = static_cast<int>((b + 1) * n / blocks);
    for (int i = begin; i < end; ++i) {
      auto& f = frames[static_cast<std::size_t>(i)];
      renderer.render(poses.samples[static_cast<std::size_t>(i)].frame_span(), mix_seed(o.seed ^ mix_seed(static_cast<std::uint64_t>(i) + 1)),
                      depth);
      if (static_cast<std::size_t>(i) < full.size()) full[static_cast<std::size_t>(i)] = depth;
      try {
        const auto v0 = std::chrono::steady_clock::now();
        f.view = make_object_view(depth, setup.camera, view_options, ws, f.start);
        f.view_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
        f.crop = ws.crop;
        f.ok = true;
      } catch (const NoForegroundError&) {
        f.ok = false;
      }
      if (!o.quiet && b == 0 && (i - begin) % 200 == 199)
        std::fprintf(stderr, "[%s] rendered %d/%d frames (%.1f s)\n", o.name.c_str(), (i - begin + 1) * blocks, n,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  });
  RenderedDataset<M> set;
  set.full_frames = std::move(full);
  for (int i = 0; i < n; ++i) {
    auto& f = frames[static_cast<std::size_t>(i)];
    if (!f.ok) {
      ++set.skipped;
      continue;
    }
    const auto& sample = poses.samples[static_cast<std::size_t>(i)];
    set.crops.push_back(std::move(f.crop));
    TrainingExample<M> ex;
    ex.view = f.view;
    ex.view.depth = &set.crops.back();
    ex.truth_params = sample.params.template cast<typename M::Scalar>();
    ex.truth_scale = static_cast<typename M::Scalar>(sample.scale);
    ex.truth = PoseCandidate<M>(model, ex.truth_params, ex.truth_scale).frames;
    set.examples.push_back(std::move(ex));
    set.starts.push_back(f.start.template cast<typename M::Scalar>());
    set.view_seconds.push_back(f.view_seconds);
    set.origin.push_back(poses.origin[static_cast<std::size_t>(i)]);
  }
  if (!o.quiet)
    std::fprintf(stderr, "[%s] %d frames rendered, %d without an object skipped (%.1f s)\n", o.name.c_str(), set.size(),
                 set.skipped, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return set;
}

}  // namespace liex::pipeline
