// Connected-component labelling and robust plane fitting.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <liex/image/connected_components.hpp>
#include <liex/image/plane_fit.hpp>
#include <liex/util/random.hpp>

TEST(Components, LabelsSizesAndConnectivity) {
  // 6 × 4:           components (8-conn)   (4-conn)
  //   1 1 0 0 0 1    A A . . . B           A A . . . B
  //   1 0 0 0 1 0    A . . . B .           A . . . C .
  //   0 1 0 0 0 0    A . . . . .           D . . . . .
  //   0 1 1 0 0 1    A A . . . E           D D . . . E
  const std::vector<std::uint8_t> m = {1, 1, 0, 0, 0, 1,  //
                                       1, 0, 0, 0, 1, 0,  //
                                       0, 1, 0, 0, 0, 0,  //
                                       0, 1, 1, 0, 0, 1};
  liex::ComponentWorkspace ws;
  EXPECT_EQ(liex::label_components(m, 6, 4, liex::Connectivity::eight, ws), 3);
  EXPECT_EQ(ws.sizes, (std::vector<std::int32_t>{6, 2, 1}));
  EXPECT_EQ(ws.labels[5], 2);
  EXPECT_EQ(ws.labels[10], 2);
  EXPECT_EQ(liex::label_components(m, 6, 4, liex::Connectivity::four, ws), 5);
  EXPECT_EQ(ws.sizes, (std::vector<std::int32_t>{3, 1, 1, 3, 1}));
  auto keep = m;
  EXPECT_EQ(liex::keep_largest_component(keep, 6, 4, liex::Connectivity::four, ws), 3);  // tie: first in raster order
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  std::vector<std::uint8_t> empty(24, 0);
  EXPECT_EQ(liex::keep_largest_component(empty, 6, 4, liex::Connectivity::eight, ws), 0);
  EXPECT_THROW(liex::label_components(m, 5, 4, liex::Connectivity::eight, ws), std::invalid_argument);
}

namespace {
// Reference labelling by breadth-first flood fill from each unlabelled set pixel in raster order.
std::vector<std::int32_t> flood_fill_labels(const std::vector<std::uint8_t>& m, int w, int h, bool eight) {
  std::vector<std::int32_t> labels(m.size(), 0), queue;
  std::int32_t next = 0;
  for (int s = 0; s < w * h; ++s) {
    if (!m[static_cast<std::size_t>(s)] || labels[static_cast<std::size_t>(s)]) continue;
    labels[static_cast<std::size_t>(s)] = ++next;
    queue.assign(1, s);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q] % w, v = queue[q] / w;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          if ((du == 0 && dv == 0) || (!eight && du != 0 && dv != 0)) continue;
          const int nu = u + du, nv = v + dv;
          if (nu < 0 || nv < 0 || nu >= w || nv >= h) continue;
          const auto i = static_cast<std::size_t>(nv * w + nu);
          if (m[i] && !labels[i]) {
            labels[i] = next;
            queue.push_back(nv * w + nu);
          }
        }
    }
  }
  return labels;
}
}  // namespace

TEST(Components, RunLabellingMatchesAFloodFillOnRandomMasks) {
  // Speckle, blobs and U shapes (components whose runs join late) at several densities and image
  // shapes, both connectivities: identical labels (numbered in raster order) and sizes.
  liex::Rng rng(42);
  liex::ComponentWorkspace ws;
  for (int trial = 0; trial < 90; ++trial) {
    // Widths 1..41, then 64, 128, 192 and 80..223: rows of one 64-pixel word or less, whole words, and
    // several words with a partial last one (runs crossing word boundaries and reaching the row end).
    const int w = trial < 60 ? 1 + (trial * 13) % 41 : trial < 66 ? 64 * (1 + trial % 3) : 60 + (trial * 67) % 200;
    const int h = 1 + (trial * 7) % 19;
    const double density = 0.1 + 0.15 * (trial % 6);
    std::vector<std::uint8_t> m(static_cast<std::size_t>(w * h));
    for (auto& x : m) x = liex::uniform01(rng) < density ? 1 : 0;
    for (const bool eight : {false, true}) {
      const auto expected = flood_fill_labels(m, w, h, eight);
      const int count = liex::label_components(m, w, h, eight ? liex::Connectivity::eight : liex::Connectivity::four, ws);
      ASSERT_EQ(ws.labels, expected) << "trial " << trial << (eight ? " 8" : " 4") << "-connected";
      std::vector<std::int32_t> sizes(static_cast<std::size_t>(count), 0);
      for (auto l : expected)
        if (l) ++sizes[static_cast<std::size_t>(l - 1)];
      ASSERT_EQ(ws.sizes, sizes);
      auto keep = m;
      const int largest = liex::keep_largest_component(keep, w, h, eight ? liex::Connectivity::eight : liex::Connectivity::four, ws);
      const int best = count ? static_cast<int>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin()) + 1 : 0;
      for (std::size_t i = 0; i < m.size(); ++i) ASSERT_EQ(keep[i], expected[i] == best && best ? 1 : 0);
      EXPECT_EQ(largest, count ? sizes[static_cast<std::size_t>(best - 1)] : 0);
      // Restricted to the set pixels' bounding box (as extract_foreground does): the same result.
      liex::PixelBox box{w, h, 0, 0};
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          if (m[static_cast<std::size_t>(v * w + u)])
            box = {std::min(box.u0, u), std::min(box.v0, v), std::max(box.u1, u + 1), std::max(box.v1, v + 1)};
      auto keep_box = m;
      liex::PixelBox kept{-1, -1, -1, -1};
      EXPECT_EQ(liex::keep_largest_component(keep_box, w, h, eight ? liex::Connectivity::eight : liex::Connectivity::four,
                                             ws, box, &kept),
                largest);
      ASSERT_EQ(keep_box, keep) << "trial " << trial;
      // The kept component's tight bounding box.
      liex::PixelBox expected_kept{w, h, 0, 0};
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          if (keep[static_cast<std::size_t>(v * w + u)])
            expected_kept = {std::min(expected_kept.u0, u), std::min(expected_kept.v0, v), std::max(expected_kept.u1, u + 1),
                             std::max(expected_kept.v1, v + 1)};
      if (largest == 0) expected_kept = {0, 0, 0, 0};
      EXPECT_EQ(kept, expected_kept) << "trial " << trial;
      // Any non-zero byte counts as set (the runs are found 64 bytes at a time).
      auto wide = m;
      const auto set_value = static_cast<std::uint8_t>(1 + (trial * 37) % 255);
      for (auto& x : wide) x = x ? set_value : std::uint8_t{0};
      liex::label_components(wide, w, h, eight ? liex::Connectivity::eight : liex::Connectivity::four, ws);
      ASSERT_EQ(ws.labels, expected) << "trial " << trial << " with set value " << 1 + (trial * 37) % 255;
    }
  }
}

TEST(Components, LargeBlobNeedsNoRecursion) {
  // A 1000 × 1000 spiral-free full image: a single component of a million pixels.
  std::vector<std::uint8_t> m(1000 * 1000, 1);
  liex::ComponentWorkspace ws;
  EXPECT_EQ(liex::label_components(m, 1000, 1000, liex::Connectivity::four, ws), 1);
  EXPECT_EQ(ws.sizes[0], 1000000);
}

TEST(PlaneFit, RansacRecoversPlaneDespiteOutliers) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.1, -1.0).normalized();
  const double c = 800.0;
  liex::Rng rng = liex::make_stream(3, 0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 700; ++i) {  // on the plane, ±0.5 mm noise
    const double x = liex::uniform(rng, -300.0, 300.0), y = liex::uniform(rng, -200.0, 200.0);
    const double z = -(c + n.x() * x + n.y() * y) / n.z() + liex::uniform(rng, -0.5, 0.5);
    pts.emplace_back(x, y, z);
  }
  for (int i = 0; i < 300; ++i)  // 30 % gross outliers in front of it
    pts.emplace_back(liex::uniform(rng, -300.0, 300.0), liex::uniform(rng, -200.0, 200.0),
                     liex::uniform(rng, 300.0, 700.0));
  const liex::PlaneFit fit = liex::fit_plane_ransac(pts);
  EXPECT_GT(fit.plane.normal.dot(n), 1.0 - 1e-5);  // oriented towards the camera like n (offset > 0)
  EXPECT_NEAR(fit.plane.offset, c, 1.0);
  EXPECT_EQ(fit.inliers, 700u);
  EXPECT_LT(fit.rms, 0.5);
  // Deterministic for a seed.
  const liex::PlaneFit again = liex::fit_plane_ransac(pts);
  EXPECT_EQ(again.plane.normal, fit.plane.normal);
  EXPECT_EQ(again.plane.offset, fit.plane.offset);
  // Points in front of the plane have positive signed distance.
  EXPECT_GT(fit.plane.signed_distance(Eigen::Vector3d(0, 0, 500)), 0.0);
  // Too few points, or no dominant plane.
  EXPECT_THROW(liex::fit_plane_ransac(std::vector<Eigen::Vector3d>(2)), std::runtime_error);
  std::vector<Eigen::Vector3d> cloud;
  for (int i = 0; i < 200; ++i)
    cloud.emplace_back(liex::uniform(rng, -1.0, 1.0) * 500, liex::uniform(rng, -1.0, 1.0) * 500,
                       liex::uniform(rng, 500.0, 1500.0));
  EXPECT_THROW(liex::fit_plane_ransac(cloud), std::runtime_error);
  const liex::Plane ls = liex::fit_plane_least_squares(std::span(pts.data(), 700));
  EXPECT_GT(ls.normal.dot(n), 1.0 - 1e-5);
}
