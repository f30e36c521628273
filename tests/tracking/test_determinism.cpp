// Reproducibility: the same seed gives the same track, for any thread count; different seeds give
// different tracks; reset() replays a track. Also the API's other forms (returning transitions and
// samplers, scalar and dynamic-size states) and its argument checks.
#include <gtest/gtest.h>

#include <atomic>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <liex/tracking.hpp>

#include "linear_gaussian.hpp"

namespace {

using namespace liex::tracking;
using liex_test::CvLikelihood;
using liex_test::CvModel;
using liex_test::CvTransition;
using liex_test::Vec2;

static_assert(Transition<CvTransition, Vec2>);
static_assert(Likelihood<CvLikelihood, Vec2>);
static_assert(Estimator<WeightedMean, Vec2>);
static_assert(Estimator<WeightedMean, double>);
static_assert(!Transition<CvLikelihood, Vec2>);
static_assert(!Likelihood<CvTransition, Vec2>);

struct Track {
  std::vector<Vec2> estimates;
  std::vector<double> ess;
  std::vector<Vec2> final_particles;
  std::vector<double> final_weights;
  double log_evidence = 0.0;
  bool operator==(const Track&) const = default;  // exact, bit-for-bit comparison of doubles
};

// The same model through the block interface (propagate_block), which must give the same particles.
struct CvBlockTransition : CvTransition {
  std::atomic<int>* calls = nullptr;
  void propagate_block(std::span<const Vec2* const> in, std::span<Vec2* const> out, liex::Rng& rng) const {
    ++*calls;
    for (std::size_t i = 0; i < in.size(); ++i) propagate(*in[i], *out[i], rng);
  }
};
static_assert(BlockTransition<CvBlockTransition, Vec2>);
static_assert(!BlockTransition<CvTransition, Vec2>);

template <class MakeTransition>
Track run_with(const ParticleFilterOptions& options, MakeTransition make, std::size_t n = 300, int steps = 30) {
  const CvModel model;
  const auto ys = liex_test::simulate_measurements(model, steps, 77);
  ParticleFilter<Vec2> pf(n, options);
  pf.initialize([&](liex::Rng& rng) { return model.sample_prior(rng); });
  Track track;
  for (const double y : ys) {
    const auto& rep = pf.step(make(model), CvLikelihood{y, model.R});
    track.estimates.push_back(pf.estimate());
    track.ess.push_back(rep.ess);
  }
  track.final_particles.assign(pf.particles().begin(), pf.particles().end());
  track.final_weights.assign(pf.weights().begin(), pf.weights().end());
  track.log_evidence = pf.log_evidence();
  return track;
}

Track run(const ParticleFilterOptions& options, std::size_t n = 300, int steps = 30) {
  return run_with(options, [](const CvModel& m) { return CvTransition{&m}; }, n, steps);
}

ParticleFilterOptions options_for(ResamplingScheme scheme, double ess_threshold, std::uint64_t seed, int threads) {
  ParticleFilterOptions o;
  o.resampling = scheme;
  o.ess_threshold = ess_threshold;
  o.seed = seed;
  o.threads = threads;
  return o;
}

const ResamplingScheme kSchemes[] = {ResamplingScheme::multinomial, ResamplingScheme::systematic,
                                     ResamplingScheme::stratified, ResamplingScheme::residual};

TEST(Determinism, SameSeedGivesIdenticalTrack) {
  for (const ResamplingScheme s : kSchemes) {
    const ParticleFilterOptions o = options_for(s, 1.0, 123, 1);
    EXPECT_TRUE(run(o) == run(o)) << to_string(s);
  }
}

TEST(Determinism, BlockPropagationGivesTheSameTrack) {
  for (const double threshold : {1.0, 0.5})
    for (const int threads : {1, 2}) {
      const ParticleFilterOptions o = options_for(ResamplingScheme::systematic, threshold, 31, threads);
      std::atomic<int> calls{0};
      const Track block = run_with(o, [&](const CvModel& m) {
        CvBlockTransition t;
        t.model = &m;
        t.calls = &calls;
        return t;
      }, 300);
      EXPECT_TRUE(block == run(o, 300)) << "threshold " << threshold << ", " << threads << " threads";
      EXPECT_GT(calls.load(), 0);
    }
}

TEST(Determinism, TrackIsIndependentOfThreadCount) {
  for (const ResamplingScheme s : kSchemes) {
    for (const double threshold : {1.0, 0.5}) {
      const Track one = run(options_for(s, threshold, 9, 1));
      EXPECT_TRUE(one == run(options_for(s, threshold, 9, 2))) << to_string(s) << " 2 threads";
      EXPECT_TRUE(one == run(options_for(s, threshold, 9, 3))) << to_string(s) << " 3 threads";
    }
  }
  // A particle count that is not a multiple of the block size, and a block per particle.
  ParticleFilterOptions o = options_for(ResamplingScheme::multinomial, 1.0, 5, 1);
  o.block_size = 1;
  const Track per_particle = run(o, 101);
  o.threads = 2;
  EXPECT_TRUE(per_particle == run(o, 101));
}

TEST(Determinism, DifferentSeedsGiveDifferentTracks) {
  const Track a = run(options_for(ResamplingScheme::systematic, 1.0, 1, 1));
  const Track b = run(options_for(ResamplingScheme::systematic, 1.0, 2, 1));
  int differing = 0;
  for (std::size_t t = 0; t < a.estimates.size(); ++t) differing += a.estimates[t] != b.estimates[t] ? 1 : 0;
  EXPECT_EQ(differing, int(a.estimates.size()));
  // ...but both track the same posterior (300 particles: within a few tenths).
  for (std::size_t t = 0; t < a.estimates.size(); ++t) EXPECT_LT((a.estimates[t] - b.estimates[t]).norm(), 0.5);
}

TEST(Determinism, ResetReplaysTheTrack) {
  const CvModel model;
  const auto ys = liex_test::simulate_measurements(model, 10, 8);
  ParticleFilter<Vec2> pf(200, options_for(ResamplingScheme::stratified, 1.0, 42, 2));
  auto play = [&] {
    pf.initialize([&](liex::Rng& rng) { return model.sample_prior(rng); });
    std::vector<Vec2> est;
    for (const double y : ys) {
      pf.step(CvTransition{&model}, CvLikelihood{y, model.R});
      est.push_back(pf.estimate());
    }
    return est;
  };
  const auto first = play();
  EXPECT_EQ(pf.step_count(), 10u);
  pf.reset();
  EXPECT_FALSE(pf.initialized());
  EXPECT_EQ(pf.step_count(), 0u);
  EXPECT_EQ(play(), first);
  pf.reset(43);
  EXPECT_EQ(pf.options().seed, 43u);
  EXPECT_NE(play(), first);
}

// The other forms of the concepts: a transition and a sampler that return the state, a scalar
// state (arithmetic mean), and a dynamic-size Eigen state.
struct ScalarWalk {
  double sigma;
  double propagate(const double& x, liex::Rng& rng) const { return x + sigma * liex::standard_normal(rng); }
};
struct ScalarGauss {
  double y;
  double log_likelihood(const double& x) const { return -0.5 * (x - y) * (x - y); }
};

TEST(Api, ScalarStateWithReturningModels) {
  static_assert(Transition<ScalarWalk, double>);
  ParticleFilter<double> pf(2000, ParticleFilterOptions{.resampling = ResamplingScheme::systematic, .seed = 3});
  pf.initialize([](liex::Rng& rng) { return liex::standard_normal(rng); });  // prior N(0, 1)
  EXPECT_NEAR(pf.estimate(), 0.0, 0.1);
  pf.step(ScalarWalk{0.0}, ScalarGauss{2.0});  // posterior N(1, 1/2): σ/√ESS ≈ 0.02
  EXPECT_NEAR(pf.estimate(), 1.0, 0.1);
}

struct DynamicWalk {
  void propagate(const Eigen::VectorXd& in, Eigen::VectorXd& out, liex::Rng& rng) const {
    for (Eigen::Index k = 0; k < in.size(); ++k) out(k) = in(k) + 0.1 * liex::standard_normal(rng);
  }
};
struct DynamicGauss {
  double log_likelihood(const Eigen::VectorXd& x) const { return -0.5 * x.squaredNorm(); }
};

TEST(Api, DynamicSizeStatesAndInitialWeights) {
  ParticleFilter<Eigen::VectorXd> pf(50, ParticleFilterOptions{.threads = 2});
  std::vector<Eigen::VectorXd> init(50, Eigen::VectorXd::Zero(5));
  std::vector<double> w(50, 0.0);
  for (int i = 0; i < 50; ++i) init[i](0) = i;
  w[10] = 1.0;
  w[20] = 3.0;
  pf.initialize(init, w);
  EXPECT_EQ(pf.estimate().size(), 5);
  EXPECT_DOUBLE_EQ(pf.estimate()(0), 0.25 * 10 + 0.75 * 20);
  EXPECT_DOUBLE_EQ(pf.effective_sample_size(), 1.0 / (0.25 * 0.25 + 0.75 * 0.75));
  pf.step(DynamicWalk{}, DynamicGauss{});
  for (const auto& p : pf.particles()) {
    EXPECT_EQ(p.size(), 5);
    EXPECT_TRUE(std::abs(p(0) - 10) < 1 || std::abs(p(0) - 20) < 1);  // only the weighted ones survive
  }
}

TEST(Api, RejectsBadArguments) {
  EXPECT_THROW(ParticleFilter<Vec2>(0), std::invalid_argument);
  EXPECT_THROW(ParticleFilter<Vec2>(10, ParticleFilterOptions{.block_size = 0}), std::invalid_argument);
  EXPECT_THROW(ParticleFilter<Vec2>(10, ParticleFilterOptions{.ess_threshold = -1.0}), std::invalid_argument);
  ParticleFilter<Vec2> pf(10);
  const CvModel model;
  EXPECT_THROW(pf.step(CvTransition{&model}, CvLikelihood{0.0, 1.0}), std::logic_error);
  EXPECT_THROW(pf.initialize(std::vector<Vec2>(9, Vec2::Zero())), std::invalid_argument);
  const std::vector<Vec2> ten(10, Vec2::Zero());
  EXPECT_THROW(pf.initialize(ten, std::vector<double>(10, 0.0)), std::invalid_argument);
  EXPECT_THROW(pf.initialize(ten, std::vector<double>(9, 1.0)), std::invalid_argument);
  std::vector<double> negative(10, 1.0);
  negative[3] = -1.0;
  EXPECT_THROW(pf.initialize(ten, negative), std::invalid_argument);
  EXPECT_FALSE(pf.initialized());
  pf.initialize(ten);
  EXPECT_TRUE(pf.initialized());
  EXPECT_EQ(pf.threads(), 1);
}

}  // namespace
