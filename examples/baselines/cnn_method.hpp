// The CNN baseline as one method of the species pipelines (examples/common/species_pipeline.hpp):
// trains the network on exactly the pipeline's training frames and evaluates it on its test frames
// with pipeline::run_method, like the RF baseline. Torch-free (the network is behind
// CnnRegressor's pimpl); only built with LIEX_WITH_CNN.
#pragma once

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <liex/io/svg_plot.hpp>
#include <liex/pipeline/evaluation.hpp>
#include <liex/pipeline/presets.hpp>

#include "baselines/cnn_baseline.hpp"

namespace liex_cnn {

struct CnnMethodOutcome {
  liex::pipeline::MethodResult result;
  CnnTrainingReport report;
  double seconds = 0;  ///< training including the preparation of the input images
};

/// The network options of the pipeline's CNN parameters.
inline CnnOptions cnn_options(const liex::pipeline::CnnParams& p, std::uint64_t seed, bool quiet, const std::string& name) {
  CnnOptions o;
  o.input = p.input;
  o.width = p.width;
  o.fc = p.fc;
  o.dropout = p.dropout;
  o.epochs = p.epochs;
  o.batch = p.batch;
  o.learning_rate = p.learning_rate;
  o.weight_decay = p.weight_decay;
  o.threads = p.threads;
  o.seed = seed;
  o.quiet = quiet;
  o.name = name;
  return o;
}

/// Trains on every frame of `train` (with p.threads LibTorch threads), then estimates every frame of
/// `test` on one thread (the input preparation is part of the timed estimate). The per-epoch test
/// loss is recorded for the loss curve only; training never looks at it.
template <liex::KinematicModel M>
CnnMethodOutcome run_cnn_method(const M& model, const liex::pipeline::RenderedDataset<M>& train,
                                const liex::pipeline::RenderedDataset<M>& test, const liex::pipeline::CnnParams& p,
                                std::uint64_t seed, bool quiet, const std::string& name,
                                const liex::JointErrorOptions& eval) {
  const auto t0 = std::chrono::steady_clock::now();
  const CnnInputOptions io{p.input, p.fixed_scale_mm};
  std::vector<CnnSample> train_samples, test_samples;
  train_samples.reserve(static_cast<std::size_t>(train.size()));
  for (const auto& ex : train.examples) train_samples.push_back(make_cnn_sample(model, ex, io));
  test_samples.reserve(static_cast<std::size_t>(test.size()));
  for (const auto& ex : test.examples) test_samples.push_back(make_cnn_sample(model, ex, io));
  CnnOptions o = cnn_options(p, seed, quiet, name + " CNN");
  CnnRegressor cnn;
  CnnMethodOutcome out;
  out.report = cnn.train(train_samples, o, test_samples);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CnnRegressor::set_threads(1);
  out.result = liex::pipeline::run_method(
      "cnn", model, test,
      [&](const liex::TrainingExample<M>& ex, const typename M::Vector3&, auto& positions) {
        const CnnFrame f = make_cnn_frame(ex.view, io);
        target_to_joints(cnn.predict(f.image), f, positions);
        return std::size_t{0};
      },
      eval);
  return out;
}

/// Training and test loss per epoch.
inline liex::LinePlot cnn_loss_plot(const std::string& title, const CnnTrainingReport& r) {
  liex::LinePlot plot;
  plot.title = title;
  plot.x_label = "epoch";
  plot.y_label = "mean squared error (target units²)";
  plot.y_min = 0;
  liex::PlotSeries train{"training loss", {}, r.train_loss, ""}, test{"test loss (monitoring only)", {}, r.validation_loss, ""};
  for (std::size_t e = 0; e < r.train_loss.size(); ++e) train.x.push_back(static_cast<double>(e + 1));
  for (std::size_t e = 0; e < r.validation_loss.size(); ++e) test.x.push_back(static_cast<double>(e + 1));
  plot.series.push_back(std::move(train));
  if (!test.y.empty()) plot.series.push_back(std::move(test));
  return plot;
}

}  // namespace liex_cnn
