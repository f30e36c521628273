// step() allocates nothing after construction: counted with a replacement of the global allocation
// functions (defined in this file; it counts for the whole test program, but only the difference
// across the filter steps is asserted), and checked through the buffers' data pointers.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <Eigen/Core>

#include <liex/lie.hpp>
#include <liex/tracking.hpp>

#include "linear_gaussian.hpp"

// The replacements pair malloc/posix_memalign with free, which GCC cannot see through.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t size, std::size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (align <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, align, size) != 0) {
    p = nullptr;
  }
  return p;
}
}  // namespace

void* operator new(std::size_t size) {
  if (void* p = counted_alloc(size, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size, 0); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_alloc(size, static_cast<std::size_t>(align))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

using namespace liex::tracking;
using liex_test::CvLikelihood;
using liex_test::CvModel;
using liex_test::CvTransition;
using liex_test::Vec2;

TEST(NoAllocation, CounterSeesAllocations) {
  static std::vector<double>* volatile sink = nullptr;  // volatile: the new/delete pair may not be elided
  const long before = g_allocations.load();
  sink = new std::vector<double>(100);
  delete sink;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(NoAllocation, StepsAllocateNothing) {
  const CvModel model;
  const auto ys = liex_test::simulate_measurements(model, 20, 1);
  for (const ResamplingScheme scheme : {ResamplingScheme::multinomial, ResamplingScheme::systematic,
                                        ResamplingScheme::stratified, ResamplingScheme::residual}) {
    for (const int threads : {1, 2}) {
      for (const double threshold : {1.0, 0.5}) {
        ParticleFilterOptions o;
        o.resampling = scheme;
        o.threads = threads;
        o.ess_threshold = threshold;
        ParticleFilter<Vec2> pf(500, o);
        pf.initialize([&](liex::Rng& rng) { return model.sample_prior(rng); });
        std::vector<const void*> particle_buffers(ys.size() + 1), weight_buffers(ys.size() + 1);
        particle_buffers[0] = pf.particles().data();
        weight_buffers[0] = pf.weights().data();
        const long before = g_allocations.load();
        for (std::size_t t = 0; t < ys.size(); ++t) {
          pf.step(CvTransition{&model}, CvLikelihood{ys[t], model.R});
          particle_buffers[t + 1] = pf.particles().data();
          weight_buffers[t + 1] = pf.weights().data();
        }
        const long allocated = g_allocations.load() - before;
        EXPECT_EQ(allocated, 0) << to_string(scheme) << ", " << threads << " threads, threshold " << threshold;
        // Double buffering: the arrays alternate between two fixed buffers.
        for (std::size_t t = 2; t < particle_buffers.size(); ++t) {
          EXPECT_EQ(particle_buffers[t], particle_buffers[t - 2]);
          EXPECT_EQ(weight_buffers[t], weight_buffers[t - 2]);
          EXPECT_NE(particle_buffers[t], particle_buffers[t - 1]);
        }
      }
    }
  }
}

struct DynamicWalk {
  void propagate(const Eigen::VectorXd& in, Eigen::VectorXd& out, liex::Rng& rng) const {
    for (Eigen::Index k = 0; k < in.size(); ++k) out(k) = in(k) + 0.1 * liex::standard_normal(rng);
  }
};
struct DynamicGauss {
  double log_likelihood(const Eigen::VectorXd& x) const { return -0.5 * x.squaredNorm(); }
};

TEST(NoAllocation, DynamicSizeStatesAfterInitialisation) {
  ParticleFilter<Eigen::VectorXd> pf(200, ParticleFilterOptions{.threads = 2});
  pf.initialize(std::vector<Eigen::VectorXd>(200, Eigen::VectorXd::Ones(6)));
  const long before = g_allocations.load();
  for (int t = 0; t < 10; ++t) pf.step(DynamicWalk{}, DynamicGauss{});
  EXPECT_EQ(g_allocations.load() - before, 0);
}

struct BrownianTransition {
  liex::BrownianMotionSE3<double> motion;
  liex::SE3d propagate(const liex::SE3d& in, liex::Rng& rng) const { return motion.step(in, rng); }
};
struct PoseLikelihood {
  liex::SE3d measured;
  double log_likelihood(const liex::SE3d& g) const { return -0.5 * (measured.inverse() * g).log().squaredNorm(); }
};

TEST(NoAllocation, Se3StatesWithKarcherMean) {
  using Filter = ParticleFilter<liex::SE3d, KarcherMeanEstimator<liex::SE3d>>;
  Filter pf(100, ParticleFilterOptions{.resampling = ResamplingScheme::systematic, .threads = 2});
  pf.initialize(std::vector<liex::SE3d>(100, liex::SE3d()));
  const BrownianTransition transition{liex::BrownianMotionSE3<double>(
      Eigen::Matrix<double, 6, 6>::Identity() * 0.01, 1.0)};
  const long before = g_allocations.load();
  for (int t = 0; t < 5; ++t) pf.step(transition, PoseLikelihood{liex::SE3d()});
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
