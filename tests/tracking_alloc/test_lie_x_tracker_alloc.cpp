// The Lie-X tracker allocates nothing per frame after the first (re-initialisations included),
// counted with a replacement of the global allocation functions, as tests/tracking/
// test_no_allocation.cpp does. The replacement counts for the whole program, which is why this
// check is a test program of its own (liex_test_tracking_alloc) rather than part of liex_test_tracking.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <liex/tracking/lie_x_tracker.hpp>

#include "tracking/tracker_fixture.hpp"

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

using Tracker = liex::tracking::LieXTracker<liex_test::TrackModel, liex_test::TrackForest, liex_test::TrackForest>;

TEST(LieXTrackerAllocation, CounterSeesAllocations) {
  static std::vector<double>* volatile sink = nullptr;  // volatile: the pair may not be elided
  const long before = g_allocations.load();
  sink = new std::vector<double>(100);
  delete sink;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(LieXTrackerAllocation, FramesAfterTheFirstAllocateNothing) {
  liex_test::TinyModelSize size;
  size.train_images = 40;
  size.metric_images = 20;
  size.rounds = 1;
  size.trees = 2;
  size.metric_trees = 3;
  const auto estimator = liex_test::train_tiny_mouse_estimator(size);
  constexpr int kJump = 8;
  const auto seq = liex_test::render_walk(14, 5, kJump);  // the jump forces a re-initialisation
  for (const int threads : {1, 2, -1}) {
    // -1: one thread with every frame checked against a full estimate (its rescues re-initialise)
    // and a share of the particles proposed around that estimate's candidates.
    liex::tracking::TrackerOptions o;
    o.threads = std::max(1, threads);
    o.particles = 64;
    o.proposal_share = 0.0;  // the paper's proposal: the jump needs a re-initialisation
    if (threads < 0) {
      o.check_every = 1;
      o.check_margin_mm = -1e9;  // every check prefers the full estimate
      o.lost_frames = 1;
      o.mode_radius_mm = 10.0;
      o.proposal_share = 0.3;
      o.proposal_candidates = 3;  // fewer than the full estimates' K_t: the workspaces swap sizes
    }
    Tracker tracker(estimator, o);
    tracker.track(seq.depth[0], seq.camera);
    const long before = g_allocations.load();
    for (std::size_t f = 1; f < seq.depth.size(); ++f) tracker.track(seq.depth[f], seq.camera);
    EXPECT_EQ(g_allocations.load() - before, 0) << threads << " threads";
    std::printf("%d threads: %d re-initialisations in frames 1-%zu\n", threads, tracker.reinitialisations(),
                seq.depth.size() - 1);
    EXPECT_GE(tracker.reinitialisations(), 1) << "the re-initialisation path was not exercised";
  }
}

}  // namespace
