// Foreground extraction (SPEC §3) on synthetic scenes and on the real NYU frame; metric cube crops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include <liex/image/preprocess.hpp>
#include <liex/io/png.hpp>
#include <liex/io/pose_sequence.hpp>
#include <liex/util/random.hpp>

#include "common/test_data.hpp"

namespace {

using liex::DepthImage;

const liex::PinholeCamera<double> kCam{200.0, 200.0, 79.5, 59.5, 160, 120, "synthetic"};

/// Depth along the ray of pixel (u, v) to the plane n·p + c = 0.
double plane_depth(const Eigen::Vector3d& n, double c, int u, int v) {
  const Eigen::Vector3d ray((u - kCam.cx) / kCam.fx, (v - kCam.cy) / kCam.fy, 1.0);
  return -c / n.dot(ray);
}

struct Scene {
  DepthImage depth;
  Eigen::Vector3d normal;
  double offset;
  int disc_pixels = 0;
  int blob_pixels = 0;
  double disc_depth_sum = 0.0;
};

/// A tilted floor ≈ 1000 mm away, a disc (radius 15 px at (60, 50)) 50 mm in front of it, a smaller
/// blob (radius 4 px at (130, 90)) 50 mm in front, and holes (0 and NaN) in the floor.
Scene disc_on_plane() {
  Scene s;
  s.normal = Eigen::Vector3d(0.1, -0.2, -1.0).normalized();
  s.offset = 1000.0 * std::abs(s.normal.z());  // depth ≈ 1000 mm along the optical axis
  s.depth.resize(160, 120);
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      double d = plane_depth(s.normal, s.offset, u, v);
      const bool disc = std::hypot(u - 60, v - 50) <= 15.0;
      const bool blob = std::hypot(u - 130, v - 90) <= 4.0;
      if (disc || blob) d -= 50.0;
      if (disc) {
        ++s.disc_pixels;
        s.disc_depth_sum += static_cast<float>(d);
      }
      s.blob_pixels += blob;
      s.depth(u, v) = static_cast<float>(d);
    }
  s.depth(5, 100) = 0.0f;
  s.depth(6, 100) = std::numeric_limits<float>::quiet_NaN();
  s.depth(100, 3) = std::numeric_limits<float>::quiet_NaN();  // a hole in the border strip
  return s;
}

template <class F>
std::string no_object_message(F&& f) {
  try {
    f();
  } catch (const liex::NoForegroundError& e) {
    return e.what();
  }
  return "<no NoForegroundError>";
}

}  // namespace

TEST(Preprocess, DiscOnFittedPlane) {
  const Scene s = disc_on_plane();
  liex::ForegroundOptions o;
  o.plane_mode = liex::BackgroundPlane::fit_border;
  o.plane_margin = 20.0f;
  liex::Foreground fg;
  liex::extract_foreground(s.depth, kCam, o, fg);
  ASSERT_TRUE(fg.plane.has_value());
  EXPECT_GT(fg.plane->plane.normal.dot(s.normal), 1.0 - 1e-9);
  EXPECT_NEAR(fg.plane->plane.offset, s.offset, 1e-3);
  EXPECT_LT(fg.plane->rms, 1e-3);
  EXPECT_EQ(fg.pixel_count, s.disc_pixels);  // the blob is a smaller component
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) ASSERT_EQ(fg.in_object(u, v), std::hypot(u - 60, v - 50) <= 15.0) << u << "," << v;
  EXPECT_EQ(fg.box, (liex::PixelBox{45, 35, 76, 66}));
  EXPECT_NEAR(fg.centre_uv.x(), 60.0, 1e-9);  // symmetric disc
  EXPECT_NEAR(fg.centre_uv.y(), 50.0, 1e-9);
  EXPECT_NEAR(fg.mean_depth, s.disc_depth_sum / s.disc_pixels, 1e-6);
  EXPECT_LT((fg.base_start - kCam.unproject(60.0, 50.0, fg.mean_depth)).norm(), 1e-9);
  ASSERT_EQ(fg.cloud.size(), std::size_t(s.disc_pixels));
  // Each cloud point is its ray's floor point moved 50 mm nearer in depth: p = (D − 50)·r with
  // n·(D·r) + c = 0, so its signed distance is −50·n·r = 50·c / D.
  for (const auto& p : fg.cloud)
    ASSERT_NEAR(fg.plane->plane.signed_distance(p), 50.0 * s.offset / (p.z() + 50.0), 0.01);
  // Without the component step the blob is kept too.
  o.largest_component = false;
  EXPECT_EQ(liex::extract_foreground(s.depth, kCam, o).pixel_count, s.disc_pixels + s.blob_pixels);
  // A given plane gives the same object.
  o.largest_component = true;
  o.plane_mode = liex::BackgroundPlane::given;
  o.plane = liex::Plane{s.normal, s.offset};
  EXPECT_EQ(liex::extract_foreground(s.depth, kCam, o).mask, fg.mask);
}

TEST(Preprocess, DepthBandFromNearestAndReuse) {
  DepthImage img(64, 48, 1500.0f);
  for (int v = 10; v < 20; ++v)
    for (int u = 20; u < 40; ++u) img(u, v) = 800.0f + float(u - 20);  // a ramp 800..819 mm
  img(2, 2) = 300.0f;  // a flying pixel in front of everything
  liex::ForegroundOptions o;
  o.band_from_nearest = 100.0f;
  o.nearest_outliers = 1;  // skip the flying pixel when finding the nearest depth
  o.largest_component = false;
  liex::Foreground fg;
  liex::extract_foreground(img, kCam, o, fg);
  EXPECT_EQ(fg.pixel_count, 200);
  EXPECT_EQ(fg.box, (liex::PixelBox{20, 10, 40, 20}));
  EXPECT_FLOAT_EQ(fg.depth_min, 800.0f);
  EXPECT_FLOAT_EQ(fg.depth_max, 819.0f);
  EXPECT_NEAR(fg.mean_depth, 809.5, 1e-9);
  EXPECT_NEAR(fg.centre_uv.x(), 29.5, 1e-9);
  EXPECT_NEAR(fg.centre_uv.y(), 14.5, 1e-9);
  // Without skipping it, the band [300, 400] mm is anchored at the flying pixel and keeps only it.
  o.nearest_outliers = 0;
  EXPECT_EQ(liex::extract_foreground(img, kCam, o).pixel_count, 1);
  // Reusing the output: same result, no reallocation of its buffers.
  o.nearest_outliers = 1;
  const auto* mask_data = fg.mask.data();
  const auto* cloud_data = fg.cloud.data();
  liex::extract_foreground(img, kCam, o, fg);
  EXPECT_EQ(fg.pixel_count, 200);
  EXPECT_EQ(fg.mask.data(), mask_data);
  EXPECT_EQ(fg.cloud.data(), cloud_data);
  // Absolute range and region of interest.
  liex::ForegroundOptions r;
  r.near = 805.0f;
  r.far = 900.0f;
  EXPECT_EQ(liex::extract_foreground(img, kCam, r).pixel_count, 150);
  r.roi = liex::PixelBox{0, 0, 30, 48};
  EXPECT_EQ(liex::extract_foreground(img, kCam, r).pixel_count, 50);
}

TEST(Preprocess, FourVersusEightConnectivity) {
  DepthImage img(10, 10, 2000.0f);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 3; ++u) img(u, v) = 500.0f;  // 9 pixels
  for (int v = 3; v < 5; ++v)
    for (int u = 3; u < 5; ++u) img(u, v) = 500.0f;  // 4 pixels touching the first at a corner
  liex::ForegroundOptions o;
  o.background_at_or_above = 1999.0f;
  o.connectivity = liex::Connectivity::eight;
  EXPECT_EQ(liex::extract_foreground(img, kCam, o).pixel_count, 13);
  o.connectivity = liex::Connectivity::four;
  EXPECT_EQ(liex::extract_foreground(img, kCam, o).pixel_count, 9);
}

TEST(Preprocess, CandidateMaskMatchesAPerPixelReference) {
  // Step 1 runs four pixels at a time where SSE2 is available: on images of odd widths full of
  // special values (0, negative, NaN, ±∞, background markers, values exactly at near and far), with
  // and without a region of interest, the mask, count, box and statistics equal a plain per-pixel
  // evaluation of the documented tests.
  const float specials[] = {0.0f, -5.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), 2000.0f, 2500.0f, 300.0f, 900.0f};
  liex::Rng rng(7);
  liex::Foreground fg;
  for (int trial = 0; trial < 24; ++trial) {
    const int w = 1 + (trial * 11) % 37, h = 1 + (trial * 5) % 13;
    DepthImage img(w, h);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        img(u, v) = liex::uniform01(rng) < 0.3 ? specials[liex::uniform_index(rng, 9)] : liex::uniform<float>(rng, 100.0f, 2600.0f);
    liex::ForegroundOptions o;
    o.near = 300.0f;
    o.far = 900.0f;
    o.background_at_or_above = 2000.0f;
    o.largest_component = false;
    if (trial % 3 == 2) o.roi = liex::PixelBox{w / 4, h / 3, w - w / 5, h};
    const liex::PixelBox roi = o.roi ? o.roi->clipped(w, h) : liex::PixelBox{0, 0, w, h};
    std::vector<std::uint8_t> expected(static_cast<std::size_t>(w * h), 0);
    int count = 0;
    liex::PixelBox box{w, h, 0, 0};
    double sum_depth = 0.0;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float d = img(u, v);
        const bool in = roi.contains(u, v) && DepthImage::valid(d) && d < 2000.0f && d >= 300.0f && d <= 900.0f;
        if (!in) continue;
        expected[static_cast<std::size_t>(v * w + u)] = 1;
        ++count;
        sum_depth += d;
        box = {std::min(box.u0, u), std::min(box.v0, v), std::max(box.u1, u + 1), std::max(box.v1, v + 1)};
      }
    if (count == 0) {
      EXPECT_THROW(liex::extract_foreground(img, kCam, o, fg), liex::NoForegroundError) << "trial " << trial;
      continue;
    }
    liex::extract_foreground(img, kCam, o, fg);
    EXPECT_EQ(fg.mask, expected) << "trial " << trial;
    EXPECT_EQ(fg.pixel_count, count);
    EXPECT_EQ(fg.box, box);
    EXPECT_NEAR(fg.mean_depth, sum_depth / count, 1e-9 * sum_depth / count);
  }
}

TEST(Preprocess, NoObjectThrowsWithReason) {
  liex::ForegroundOptions o;
  o.background_at_or_above = 2000.0f;
  const DepthImage background(32, 24, 2001.0f);
  EXPECT_NE(no_object_message([&] { liex::extract_foreground(background, kCam, o); }).find("no valid depth"),
            std::string::npos);
  const DepthImage nans(32, 24, std::numeric_limits<float>::quiet_NaN());
  EXPECT_NE(no_object_message([&] { liex::extract_foreground(nans, kCam, o); }).find("no valid depth"),
            std::string::npos);
  const DepthImage zeros(32, 24);
  EXPECT_THROW(liex::extract_foreground(zeros, kCam, o), liex::NoForegroundError);
  EXPECT_NE(no_object_message([&] { liex::extract_foreground(DepthImage(), kCam, o); }).find("empty"),
            std::string::npos);
  liex::ForegroundOptions band;
  band.near = 100.0f;
  band.far = 200.0f;
  const std::string msg = no_object_message([&] { liex::extract_foreground(DepthImage(8, 8, 900.0f), kCam, band); });
  EXPECT_NE(msg.find("64 valid pixels, none in the depth range [100, 200] mm"), std::string::npos) << msg;
  // A bare floor: the plane removes everything.
  liex::ForegroundOptions plane;
  plane.plane_mode = liex::BackgroundPlane::given;
  plane.plane = liex::Plane::at_depth(1000.0);
  EXPECT_NE(no_object_message([&] { liex::extract_foreground(DepthImage(8, 8, 1000.0f), kCam, plane); })
                .find("background plane"),
            std::string::npos);
  // NoForegroundError is a std::runtime_error.
  EXPECT_THROW(liex::extract_foreground(background, kCam, o), std::runtime_error);
  // A plane fit without enough border pixels is a (different) runtime_error.
  liex::ForegroundOptions fit;
  fit.plane_mode = liex::BackgroundPlane::fit_border;
  DepthImage island(32, 24);
  island(16, 12) = 500.0f;
  EXPECT_THROW(liex::extract_foreground(island, kCam, fit), std::runtime_error);
}

TEST(Preprocess, CubeCropProjectsTheCube) {
  const auto cam = liex::cameras::nyu_kinect();
  const liex::CubeCrop c = liex::cube_crop(cam, 320.0, 240.0, 500.0, 250.0);
  // Half extents 125·588.03/500 = 147.0 px and 125·587.07/500 = 146.8 px (|fy|: NYU's fy is negative).
  EXPECT_EQ(c.box, (liex::PixelBox{173, 94, 468, 387}));
  EXPECT_FLOAT_EQ(c.near, 375.0f);
  EXPECT_FLOAT_EQ(c.far, 625.0f);
  EXPECT_EQ(c.box.clipped(640, 480), c.box);
  const liex::CubeCrop edge = liex::cube_crop(cam, 10.0, 10.0, 500.0, 250.0);
  EXPECT_EQ(edge.box.clipped(640, 480), (liex::PixelBox{0, 0, 158, 157}));
  EXPECT_THROW(liex::cube_crop(cam, 1.0, 1.0, 0.0), std::invalid_argument);
}

TEST(Preprocess, NyuFrameBaseStartNearPalm) {
  LIEX_REQUIRE_DATA("nyu/depth_1_0000001.png");
  LIEX_REQUIRE_DATA("nyu/nyu_test_groundtruth_label_first200.txt");
  const auto depth = liex::read_depth_png_nyu(liex_test::data_dir() / "nyu/depth_1_0000001.png");
  const auto labels =
      liex::read_pose_sequence(liex_test::data_dir() / "nyu/nyu_test_groundtruth_label_first200.txt", 14);
  const auto cam = liex::cameras::nyu_kinect();
  const Eigen::Vector3d palm_uvd = labels.joint(0, 13);
  const Eigen::Vector3d palm = cam.unproject(palm_uvd);

  // The hand is the nearest object (≥ 731 mm; the body is ≈ 900–1100 mm, the background 2001 mm).
  liex::ForegroundOptions o;
  o.background_at_or_above = 2000.0f;
  o.band_from_nearest = 100.0f;
  const liex::Foreground hand = liex::extract_foreground(depth, cam, o);
  const double err3 = (hand.base_start - palm).norm(), err2 = (hand.centre_uv - palm_uvd.head<2>()).norm();
  // A 250 mm band (the NYU cube size) also takes in the forearm down to the image edge.
  o.band_from_nearest = 250.0f;
  const liex::Foreground arm = liex::extract_foreground(depth, cam, o);
  const double arm3 = (arm.base_start - palm).norm(), arm2 = (arm.centre_uv - palm_uvd.head<2>()).norm();
  std::printf("NYU frame 1 base start vs palm: band 100 mm: %d px, %.1f mm / %.1f px; "
              "band 250 mm: %d px, %.1f mm / %.1f px\n",
              hand.pixel_count, err3, err2, arm.pixel_count, arm3, arm2);
  // Measured: band 100 → 25.8 mm (17.7 px; the centre is pulled towards the wrist, and the mean surface
  // depth lies ≈ 14 mm in front of the palm joint), band 250 → 72.2 mm (51.3 px, the forearm).
  EXPECT_LT(err3, 30.0);
  EXPECT_LT(err2, 22.0);
  EXPECT_LT(arm3, 80.0);
  EXPECT_LT(arm2, 60.0);
  EXPECT_GT(hand.mean_depth, 731.0);
  EXPECT_LT(hand.mean_depth, palm.z());
  EXPECT_TRUE(hand.box.contains(static_cast<int>(palm_uvd.x()), static_cast<int>(palm_uvd.y())));
}
