// The species pipelines behind liex-fish, liex-mouse and liex-hand: render training and test data
// with the species' camera set-up, train Lie-X (and the baselines), evaluate every method on the
// same test frames, and print and write the paper's table, plots, overlays and the trained model.
//
//   liex-mouse --preset quick --out out/mouse --json out/mouse.json
//   liex-fish  --preset standard --train a.txt,b.txt --test c.txt --threads 2
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <liex/estimation/serialize.hpp>
#include <liex/pipeline/evaluation.hpp>
#include <liex/pipeline/figures.hpp>
#include <liex/pipeline/presets.hpp>

#include "common/cli.hpp"
#include "common/nyu_frame.hpp"
#include "common/report_json.hpp"
#if LIEX_WITH_CNN
#include "baselines/cnn_method.hpp"
#endif

namespace liex_cli {

struct SpeciesSettings {
  std::string preset = "standard";
  std::string train, test, out, json, data;
  std::string model;  ///< evaluate this saved estimator instead of training Lie-X
  std::uint64_t seed = 1;
  int threads = 0;
  int candidates = 0;  ///< override K_t (0 = the preset's)
  std::vector<std::string> overrides;
  bool quiet = false;
};

inline void add_species_options(CLI::App& app, SpeciesSettings& s) {
  app.add_option("--preset", s.preset, "quick (minutes) | standard (reference result) | paper (the paper's parameters)")
      ->check(CLI::IsMember({"quick", "standard", "paper"}));
  app.add_option("--train", s.train, "training pose-sequence files, comma-separated (default: the preset's real data)");
  app.add_option("--test", s.test, "test pose-sequence file (default: the preset's real data)");
  app.add_option("--out", s.out, "folder for plots, overlays, per-frame errors and the model");
  app.add_option("--json", s.json, "write the results as JSON here");
  app.add_option("--data", s.data, "real-data folder (default $LIEX_DATA_DIR or ../shared/data)");
  app.add_option("--seed", s.seed, "seed of every random stream (rendering noise, initial poses, training)");
  app.add_option("--threads", s.threads, "threads for rendering and training (0 = all cores); estimation is timed on one");
  app.add_option("--candidates", s.candidates, "K_t: initial poses per test frame (default: the preset's)");
  app.add_option("--model", s.model,
                 "evaluate this saved estimator (--out DIR writes DIR/model.liexmodel) instead of training Lie-X; "
                 "K_t, the view and the selection come from the file unless --candidates / --set K_t override them");
  app.add_option("--set", s.overrides, "override a preset parameter, e.g. --set metric.trees=20 (docs/pipelines.md)");
  app.add_flag("--quiet", s.quiet, "no progress on stderr");
}

inline std::vector<std::filesystem::path> split_paths(const std::string& text) {
  std::vector<std::filesystem::path> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) out.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

/// Training and test poses: the given files, else the preset's real files, else (no data folder)
/// the species' pose sampler, saying so.
template <liex::KinematicModel M>
void plan_poses(const M& model, const liex::pipeline::PipelineConfig& c, const SpeciesSettings& s,
                liex::pipeline::PoseList& train, liex::pipeline::PoseList& test, std::string& source) {
  namespace lp = liex::pipeline;
  const auto setup = liex::render::setups::for_species(c.species);
  liex::render::SequenceOptions so;
  so.to_mm = c.data.to_mm;
  const std::filesystem::path root = s.data.empty() ? data_dir() : std::filesystem::path(s.data);
  std::vector<std::filesystem::path> train_files = split_paths(s.train), test_files = split_paths(s.test);
  bool have_defaults = !c.data.train_files.empty();
  for (const auto& f : c.data.train_files) have_defaults = have_defaults && std::filesystem::exists(root / f);
  for (const auto& f : c.data.test_files) have_defaults = have_defaults && std::filesystem::exists(root / f);
  if (train_files.empty() && have_defaults)
    for (const auto& f : c.data.train_files) train_files.push_back(root / f);
  if (test_files.empty() && have_defaults)
    for (const auto& f : c.data.test_files) test_files.push_back(root / f);
  const int sampled_train = c.data.train_frames > 0 ? c.data.train_frames : 400;
  const int sampled_test = c.data.test_frames > 0 ? c.data.test_frames : 100;
  if (!train_files.empty()) {
    train = lp::poses_from_files(c.species, model, train_files, so, c.data.train_stride, c.data.train_frames);
    source = "train: files";
    const auto sampled = static_cast<int>(std::lround(c.data.train_augment * static_cast<double>(train.samples.size())));
    if (sampled > 0) {
      const auto extra = lp::poses_from_sampler(setup, sampled, liex::mix_seed(s.seed ^ 0xA06Dull));
      train.samples.insert(train.samples.end(), extra.samples.begin(), extra.samples.end());
      train.origin.insert(train.origin.end(), extra.origin.begin(), extra.origin.end());
      source += " + " + std::to_string(sampled) + " sampled";
    }
  } else {
    train = lp::poses_from_sampler(setup, sampled_train, liex::mix_seed(s.seed ^ 0x7A11ull));
    source = "train: pose sampler";
    if (!c.data.train_files.empty())
      std::fprintf(stderr, "note: real data not found under '%s'; using the %s pose sampler instead\n",
                   root.string().c_str(), std::string(liex::render::species_name(c.species)).c_str());
  }
  if (!test_files.empty()) {
    test = lp::poses_from_files(c.species, model, test_files, so, c.data.test_stride, c.data.test_frames);
    source += ", test: files";
  } else {
    const std::uint64_t test_seed = c.data.test_seed > 0 ? liex::mix_seed(c.data.test_seed ^ 0x7E57ull) : liex::mix_seed(s.seed ^ 0x7E57ull);
    test = lp::poses_from_sampler(setup, sampled_test, test_seed);
    source += c.data.test_seed > 0 ? ", test: pose sampler (test.seed " + std::to_string(c.data.test_seed) + ")" : ", test: pose sampler";
  }
}

/// Writes per-frame errors of every method as CSV, `confidence`'s predicted error (Lie-X's; the
/// last method when null) and, when given, the error of each frame's best Lie-X candidate.
inline void write_frame_errors(const std::filesystem::path& path, const std::vector<const liex::pipeline::MethodResult*>& ms,
                               const std::vector<std::string>& origin, const liex::pipeline::MethodResult* confidence,
                               const std::vector<double>* best_candidate = nullptr) {
  if (!confidence) confidence = ms.back();
  if (best_candidate && best_candidate->size() != origin.size()) best_candidate = nullptr;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path.string() + ": cannot open for writing");
  f << "frame,origin";
  for (const auto* m : ms) f << ',' << m->name << "_mm";
  f << ",liex_predicted_mm" << (best_candidate ? ",liex_best_candidate_mm" : "") << '\n';
  for (std::size_t i = 0; i < origin.size(); ++i) {
    f << i << ',' << origin[i];
    for (const auto* m : ms) f << ',' << m->errors.per_frame_mean_mm[i];
    f << ',' << confidence->predicted_error_mm[i];
    if (best_candidate) f << ',' << (*best_candidate)[i];
    f << '\n';
  }
}

template <liex::KinematicModel M>
int run_species_pipeline(const char* program, liex::render::Species species, const M& model, int argc, char** argv) {
  namespace lp = liex::pipeline;
  CLI::App app{std::string(program) + ": render, train and evaluate Lie-X pose estimation for the " +
               std::string(liex::render::species_name(species))};
  SpeciesSettings s;
  add_species_options(app, s);
  CLI11_PARSE(app, argc, argv);
  return guarded_main(program, [&] {
    const auto wall0 = std::chrono::steady_clock::now();
    lp::PipelineConfig c = lp::make_config(species, lp::parse_preset(s.preset));
    for (const auto& o : s.overrides) lp::apply_override(c, o);
    if (s.candidates > 0) c.estimator.candidates = s.candidates;
    bool any_method = c.run_liex || c.run_rf;
#if LIEX_WITH_CNN
    any_method = any_method || c.cnn.run;
#endif
    if (!any_method) throw std::invalid_argument("nothing to run: --set liex=0 leaves no method (enable rf or cnn)");
    c.training.threads = s.threads;
    c.training.seed = s.seed;
    c.training.quiet = s.quiet;
    c.training.cascade.name = std::string(liex::render::species_name(species)) + " cascade";
    const std::string name(liex::render::species_name(species));
    auto setup = liex::render::setups::for_species(species);
    if (c.mouse_tail) {
      liex::render::MouseBodyParams body;
      body.tail = true;
      body.tail_floor_mm = static_cast<float>(liex::render::setups::mouse_floor_mm);
      setup.body = liex::render::MouseBody(body);
    }

    using Forest = liex::learn::RandomForestRegressor<liex::PoseIndexedFeature>;
    using Estimator = liex::PoseEstimator<M, Forest, Forest>;
    std::optional<Estimator> estimator;  // absent with --set liex=0 (the baselines only)
    const bool loaded = !s.model.empty();
    if (loaded) {
      if (!c.run_liex) throw std::invalid_argument("--model " + s.model + " with --set liex=0: the model would not be used");
      estimator.emplace(liex::load_estimator<M, Forest, Forest>(s.model, model));
      // The file's inference options (K_t, selection, view), then the command line's K_t.
      c.estimator = estimator->options();
      c.view = c.estimator.view;
      if (c.estimator.selection == liex::CandidateSelection::metric_consensus) {
        c.consensus_fraction = c.estimator.consensus_fraction;
        c.consensus_radius = c.estimator.consensus_radius;
      }
      c.estimator.selection = liex::CandidateSelection::learned_metric;  // the "Lie-X" row
      for (const auto& o : s.overrides) lp::apply_override(c, o);
      if (s.candidates > 0) c.estimator.candidates = s.candidates;
    }
    if (const std::string problem = liex::validate_estimator_options(c.estimator); !problem.empty())
      throw std::invalid_argument("estimator options after --set: " + problem);
    if (c.retrain_metric && !loaded) throw std::invalid_argument("--set retrain.metric=1 needs --model (the cascade to keep)");
    if (c.retrain_head_tail && !loaded)
      throw std::invalid_argument("--set retrain.headtail=1 needs --model (the cascade and metric to keep)");
    if (c.retrain_head_tail && c.retrain_metric)
      throw std::invalid_argument("--set retrain.headtail=1 with retrain.metric=1: retrain.metric with headtail=1 trains both");
    // Lie-X is trained here (whole, its metric for the loaded cascade, or its head/tail check).
    const bool trained_here = c.run_liex && (!loaded || c.retrain_metric || c.retrain_head_tail);
    // Training frames: for Lie-X unless loaded, and for the baselines.
    bool need_train = trained_here;
    need_train = need_train || c.run_rf;
#if LIEX_WITH_CNN
    need_train = need_train || c.cnn.run;
#endif

    lp::PoseList train_poses, test_poses;
    std::string source;
    plan_poses(model, c, s, train_poses, test_poses, source);
    lp::DatasetOptions dopt;
    dopt.seed = liex::mix_seed(s.seed ^ 0xD47Aull);
    dopt.threads = s.threads;
    dopt.quiet = s.quiet;
    dopt.name = name + " train";
    const auto train = need_train ? lp::render_dataset(model, setup, train_poses, c.view, dopt) : lp::RenderedDataset<M>{};
    dopt.seed = liex::mix_seed(s.seed ^ 0x7E57D47Aull);
    dopt.name = name + " test";
    dopt.keep_full_frames = 3;
    const auto test = lp::render_dataset(model, setup, test_poses, c.view, dopt);
    if ((need_train && train.size() == 0) || test.size() == 0)
      throw std::runtime_error("no usable rendered frames (object never visible)");

    lp::TrainingReport trep;
    if (c.run_liex && !loaded) {
      estimator.emplace(lp::train_lie_x(model, train, c.training, c.estimator, &trep));
      c.estimator.initial = estimator->options().initial;  // with the area calibration training measured
    } else if (c.run_liex && c.retrain_metric) {
      auto retrained = lp::retrain_metric(model, train, *estimator, c.training, &trep);
      estimator.emplace(std::move(retrained));
    } else if (c.run_liex && c.retrain_head_tail) {
      auto retrained = lp::retrain_head_tail(model, train, *estimator, c.training, &trep);
      estimator.emplace(std::move(retrained));
      c.estimator.head_tail_check = true;
    }

    // The RF baseline on the same frames.
    std::optional<liex::baseline::RFBaseline<M>> rf;
    double rf_seconds = 0;
    if (c.run_rf) {
      auto rp = c.rf;
      rp.threads = s.threads;
      rp.seed = liex::mix_seed(s.seed ^ 0x5F0A1ull);
      rp.quiet = s.quiet;
      const auto t0 = std::chrono::steady_clock::now();
      rf.emplace(liex::baseline::RFBaseline<M>::train(model, train.examples, rp));
      rf_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    liex::JointErrorOptions eval;
    const std::uint64_t test_seed = liex::mix_seed(s.seed ^ 0x1E57ull);
    auto single = c.estimator;
    single.candidates = 1;
    auto average = c.estimator;
    average.selection = liex::CandidateSelection::average;
    auto consensus = c.estimator;
    consensus.selection = liex::CandidateSelection::metric_consensus;
    consensus.consensus_fraction = c.consensus_fraction;
    consensus.consensus_radius = c.consensus_radius;
    const bool run_consensus = c.consensus_fraction > 0;
    // With a head/tail check (beyond the paper) also the pick of the metric alone.
    const bool run_unchecked = estimator && estimator->head_tail_check() && c.estimator.head_tail_check;
    auto unchecked = c.estimator;
    unchecked.head_tail_check = false;
    lp::MethodResult r_single, r_average, r_liex, r_consensus, r_rf, r_unchecked;
    lp::MetricAgreement agreement;
    if (estimator) {
      r_single = lp::run_lie_x("liex_single_init", *estimator, single, test, test_seed, eval);
      r_average = lp::run_lie_x("liex_no_metric", *estimator, average, test, test_seed, eval);
      r_liex = lp::run_lie_x("liex", *estimator, c.estimator, test, test_seed, eval, &agreement);
      if (run_consensus) r_consensus = lp::run_lie_x("liex_consensus", *estimator, consensus, test, test_seed, eval);
      if (run_unchecked) r_unchecked = lp::run_lie_x("liex_no_head_tail", *estimator, unchecked, test, test_seed, eval);
    }
    std::vector<const lp::MethodResult*> methods;
    std::vector<std::string> labels;
    if (rf) {
      typename liex::baseline::RFBaseline<M>::Workspace rws;
      r_rf = lp::run_method("rf", model, test, [&](const liex::TrainingExample<M>& ex, const typename M::Vector3&, auto& out) {
        const auto res = rf->estimate(ex.view, rws);
        out = res.positions;
        return res.nodes_visited;
      }, eval);
      methods.push_back(&r_rf);
      labels.push_back("RF baseline");
    }
#if LIEX_WITH_CNN
    // The CNN baseline on the same frames (docs/cnn-baseline.md).
    std::optional<liex_cnn::CnnMethodOutcome> cnn;
    if (c.cnn.run) {
      cnn = liex_cnn::run_cnn_method(model, train, test, c.cnn, liex::mix_seed(s.seed ^ 0xC22ull), s.quiet, name, eval);
      methods.push_back(&cnn->result);
      labels.push_back("CNN baseline");
    }
#endif
    if (estimator) {
      for (const auto* m : {&r_single, &r_average, &r_liex}) methods.push_back(m);
      for (const char* l : {"Lie-X w/o multiple initial poses", "Lie-X w/o learned metric", "Lie-X"}) labels.push_back(l);
      if (run_consensus) {
        methods.push_back(&r_consensus);
        labels.push_back("Lie-X, metric consensus (beyond)");
      }
      if (run_unchecked) {
        methods.push_back(&r_unchecked);
        labels.push_back("Lie-X w/o head/tail check (beyond)");
      }
    }

    if (need_train)
      std::printf("%s, preset %s: %d training frames, %d test frames (%s; %d + %d frames without an object skipped)\n",
                  name.c_str(), s.preset.c_str(), train.size(), test.size(), source.c_str(), train.skipped, test.skipped);
    else
      std::printf("%s, preset %s: model %s, %d test frames (%s; %d frames without an object skipped)\n", name.c_str(),
                  s.preset.c_str(), s.model.c_str(), test.size(), source.substr(source.find("test:")).c_str(), test.skipped);
    if (rf) std::printf("training: RF baseline %.1f s\n", rf_seconds);
#if LIEX_WITH_CNN
    if (cnn)
      std::printf("training: CNN baseline %.1f s (%d epochs, input %d², %lld parameters, final training loss %.5f, test loss %.5f)\n",
                  cnn->seconds, cnn->report.epochs, c.cnn.input, static_cast<long long>(cnn->report.parameters),
                  cnn->report.train_loss.back(), cnn->report.validation_loss.empty() ? 0.0 : cnn->report.validation_loss.back());
#endif
    if (estimator && loaded && trained_here && !c.retrain_head_tail)  // (retrain.headtail: the line below)
      std::printf("training: metric %.1f s (%d samples) for the cascade of %s\n", trep.metric_seconds, trep.metric_samples,
                  s.model.c_str());
    else if (estimator && trained_here && !loaded)
      std::printf("training: cascade %.1f s (%d images × K = %d, C = %d), metric %.1f s (%d samples)\n", trep.cascade_seconds,
                  trep.cascade_images, c.training.initial_poses, c.training.cascade.rounds, trep.metric_seconds,
                  trep.metric_samples);
    if (estimator && trained_here && estimator->head_tail_check())
      std::printf("training: head/tail check %.1f s (reversed poses %.2f mm off)\n", trep.head_tail_seconds,
                  static_cast<double>(estimator->head_tail_check()->reversed_error_mm()));
    std::printf("%-36s %14s %10s %14s\n", "method", "mean error mm", "fps (1 thr)", "nodes/frame");
    for (std::size_t i = 0; i < methods.size(); ++i)
      std::printf("%-36s %14.3f %10.1f %14.0f\n", labels[i].c_str(), methods[i]->errors.mean_joint_error_mm, methods[i]->fps,
                  methods[i]->nodes_per_frame);
    if (estimator && c.estimator.initial.area_scale > 0)
      std::printf("initial scales: U[%.3g, %.3g] x the frame's area estimate (k = %.4f mm per unit scale)\n",
                  c.estimator.initial.scale_min, c.estimator.initial.scale_max, c.estimator.initial.area_scale);
    if (estimator)
      std::printf("K_t = %d; learned metric vs true error of %d test candidates: Spearman %.3f (within frames %.3f); "
                  "best candidate in hindsight %.3f mm\n",
                  c.estimator.candidates, agreement.candidates, agreement.spearman, agreement.within_frame_spearman,
                  agreement.oracle_error_mm);

    nlohmann::ordered_json doc;
    doc["species"] = name;
    doc["preset"] = s.preset;
    if (need_train) doc["n_train"] = train.size();
    else doc["n_train"] = nullptr;
    if (loaded) doc["model"] = s.model;
    doc["n_test"] = test.size();
    nlohmann::ordered_json jm;
    for (const auto* m : methods) {
      nlohmann::ordered_json e = error_report_json(m->errors);
      nlohmann::ordered_json entry;
      entry["mean_joint_error_mm"] = m->errors.mean_joint_error_mm;
      entry["fps"] = m->fps;
      entry["preprocess_ms_per_frame"] = lp::preprocess_ms_per_frame(test);
      entry["nodes_per_frame"] = m->nodes_per_frame;
      entry["per_joint_mm"] = e["per_joint_mm"];
      entry["frac_mean_within_mm"] = e["frac_mean_within_mm"];
      entry["frac_max_within_mm"] = e["frac_max_within_mm"];
      jm[m->name] = entry;
    }
#if LIEX_WITH_CNN
    if (cnn) {
      auto& e = jm["cnn"];
      e["epochs"] = cnn->report.epochs;
      e["training_seconds"] = cnn->seconds;
      e["final_loss"] = cnn->report.train_loss.back();
      e["final_test_loss"] = cnn->report.validation_loss.empty() ? 0.0 : cnn->report.validation_loss.back();
      e["train_loss"] = cnn->report.train_loss;
      e["test_loss"] = cnn->report.validation_loss;
      e["parameters"] = {{"input", c.cnn.input}, {"width", c.cnn.width}, {"fc", c.cnn.fc}, {"batch", c.cnn.batch},
                         {"learning_rate", c.cnn.learning_rate}, {"weight_decay", c.cnn.weight_decay},
                         {"dropout", c.cnn.dropout}, {"fixed_scale_mm", c.cnn.fixed_scale_mm}, {"threads", c.cnn.threads},
                         {"weights", cnn->report.parameters}};
    }
#endif
    doc["methods"] = jm;
    if (estimator) {
      doc["metric_spearman"] = agreement.spearman;
      doc["metric_spearman_candidates"] = agreement.candidates;
      doc["metric_spearman_within_frame"] = agreement.within_frame_spearman;
      doc["oracle_candidate_mm"] = agreement.oracle_error_mm;
    }
    doc["parameters"] = {{"K", c.training.initial_poses},
                         {"K_t", c.estimator.candidates},
                         {"consensus_fraction", c.consensus_fraction},
                         {"consensus_radius", c.consensus_radius},
                         {"train_augment", c.data.train_augment},
                         {"initial_scale_range", {c.estimator.initial.scale_min, c.estimator.initial.scale_max}},
                         {"initial_area_scale", c.estimator.initial.area_scale},
                         {"C", c.training.cascade.rounds},
                         {"cascade_trees", c.training.cascade_forest.trees},
                         {"cascade_depth", c.training.cascade_forest.tree.max_depth},
                         {"candidate_features", c.training.cascade_forest.tree.candidate_features},
                         {"metric_trees", c.training.metric_forest.trees},
                         {"metric_depth", c.training.metric_forest.tree.max_depth},
                         {"patch_mm", 2 * c.training.cascade.sampling.half_x},
                         {"seed", s.seed}};
    if (c.mouse_tail) doc["parameters"]["mouse_tail"] = true;
    if (estimator && trained_here)
      doc["training_seconds"] = {{"cascade", trep.cascade_seconds}, {"metric", trep.metric_seconds}, {"head_tail", trep.head_tail_seconds}, {"rf", rf_seconds}};
    else
      doc["training_seconds"] = {{"rf", rf_seconds}};
#if LIEX_WITH_CNN
    if (cnn) doc["training_seconds"]["cnn"] = cnn->seconds;
#endif

    if (!s.out.empty()) {
      const std::filesystem::path out = s.out;
      std::filesystem::create_directories(out);
      liex::write_svg(out / "cdf.svg", lp::cdf_plot(name + " (" + s.preset + "): cumulative mean joint error", methods));
      write_frame_errors(out / "frame_errors.csv", methods, test.origin, estimator ? &r_liex : nullptr,
                         estimator ? &agreement.frame_oracle_mm : nullptr);
      // Overlays of the first test frames: truth green, Lie-X yellow.
      for (std::size_t f = 0; estimator && f < test.full_frames.size() && f < static_cast<std::size_t>(test.size()); ++f) {
        auto truth = liex::make_joint_array<typename M::Vector3>(model, M::Vector3::Zero());
        auto est = truth;
        for (int j = 0; j < model.num_joints(); ++j) {
          truth[static_cast<std::size_t>(j)] = test.examples[f].truth[static_cast<std::size_t>(j)].translation();
          est[static_cast<std::size_t>(j)] = r_liex.predictions.joint(static_cast<int>(f), j).template cast<typename M::Scalar>();
        }
        const auto box = lp::joints_box(model, setup.camera, {truth, est});
        const int zoom = std::max(1, 320 / std::max(1, std::max(box.width(), box.height())));
        liex::write_rgb_png(out / ("overlay_" + std::to_string(f) + ".png"),
                            lp::skeleton_overlay(model, test.full_frames[f], setup.camera, box,
                                                 {{truth, liex::colours::green}, {est, liex::colours::yellow}}, zoom));
      }
      doc["outputs"] = {{"cdf", (out / "cdf.svg").string()}, {"frame_errors", (out / "frame_errors.csv").string()}};
      if (estimator) {
        // The K_t candidates of test frame 0 with learned and true scores.
        liex::EstimatorWorkspace<M> ws;
        liex::Rng rng = liex::make_stream(test_seed, 0);
        auto o = c.estimator;
        o.threads = 1;
        estimator->set_options(o);
        estimator->estimate_view(test.examples[0].view, test.starts[0], rng, ws);
        lp::write_candidate_grid(out / "candidates_frame0", model, test.examples[0].view, test.examples[0].truth,
                                 ws.candidates, ws.scores);
        if (trained_here) liex::save_estimator(out / "model.liexmodel", *estimator);
        doc["outputs"] = {{"model", trained_here ? (out / "model.liexmodel").string() : s.model},
                          {"cdf", (out / "cdf.svg").string()},
                          {"frame_errors", (out / "frame_errors.csv").string()},
                          {"candidates", (out / "candidates_frame0.svg").string()}};
      }
#if LIEX_WITH_CNN
      if (cnn) liex::write_svg(out / "cnn_loss.svg", liex_cnn::cnn_loss_plot(name + " (" + s.preset + "): CNN baseline loss", cnn->report));
#endif
#if LIEX_WITH_CNN
      if (cnn) doc["outputs"]["cnn_loss"] = (out / "cnn_loss.svg").string();
#endif
      std::printf("wrote %s (%scdf.svg, frame_errors.csv%s%s)\n", out.string().c_str(),
                  estimator && trained_here ? "model.liexmodel, " : "",
                  estimator ? ", overlay_*.png, candidates_frame0.{png,svg,csv}" : "",
                  doc["outputs"].contains("cnn_loss") ? ", cnn_loss.svg" : "");
    }
    if constexpr (std::is_same_v<M, liex::HandSkeleton>) {
      // The estimate on a real NYU frame (the rendered test set above comes from the pose sampler).
      std::optional<NyuFrameResult> nyu;
      try {
        if (estimator) nyu = estimate_nyu_frame1(*estimator, model, s.out);
      } catch (const std::exception& e) {  // the model and the tables above are kept
        std::fprintf(stderr, "warning: real NYU test frame 1 not estimated: %s\n", e.what());
      }
      if (nyu) {
        std::printf("real NYU test frame 1 (nyu/depth_1_0000001.png): 14-joint mean error %.2f mm, predicted %.2f mm "
                    "(%d object pixels)%s\n",
                    nyu->mean_joint_error_mm, static_cast<double>(nyu->predicted_error_mm), nyu->object_pixels,
                    s.out.empty() ? "" : "; overlay nyu_frame1.png");
        doc["nyu_frame1"] = {{"mean_joint_error_mm", nyu->mean_joint_error_mm},
                             {"predicted_error_mm", nyu->predicted_error_mm},
                             {"object_pixels", nyu->object_pixels}};
      }
    }
    doc["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (!s.json.empty()) {
      write_json(s.json, doc);
      std::printf("wrote %s\n", s.json.c_str());
    }
    return 0;
  });
}

}  // namespace liex_cli
