// Statistics of the left-invariant Brownian motion on SE(3).
#include <gtest/gtest.h>

#include <liex/lie.hpp>

namespace {

Eigen::Matrix<double, 6, 6> test_covariance() {
  // A full, correlated covariance: A Aᵀ for a fixed A, rotational std ≈ 0.2 rad/√s, translational ≈ 2 mm/√s.
  Eigen::Matrix<double, 6, 6> a;
  a << 0.20, 0.00, 0.00, 0.0, 0.0, 0.0,
       0.05, 0.15, 0.00, 0.0, 0.0, 0.0,
       0.00, 0.04, 0.25, 0.0, 0.0, 0.0,
       0.30, 0.00, 0.00, 2.0, 0.0, 0.0,
       0.00, 0.00, 0.20, 0.5, 1.5, 0.0,
       0.00, 0.00, 0.00, 0.0, 0.3, 2.5;
  return a * a.transpose();
}

// Over many seeded paths the sample covariance of log(g0⁻¹ g(kδ)) matches k·δ·C. With N paths the
// standard error of entry (i, j) is sqrt((Σᵢᵢ Σⱼⱼ + Σᵢⱼ²)/N); we allow 4.5 standard errors plus the
// second-order (BCH) bias, which is O(|kδC|²) and below 1 % here.
TEST(Brownian, CovarianceGrowsLinearlyInTime) {
  const auto c = test_covariance();
  const double delta = 0.02;
  const int k = 10, n = 6000;
  const liex::BrownianMotionSE3<double> motion(c, delta);
  liex::Rng rng(1234);
  const liex::SE3d g0 = liex::SE3d::exp((liex::Twist<double>() << 0.3, -1.0, 2.0, 10, 20, 30).finished());
  std::vector<liex::Twist<double>> logs;
  logs.reserve(n);
  for (int p = 0; p < n; ++p) {
    liex::SE3d g = g0;
    for (int s = 0; s < k; ++s) g = motion.step(g, rng);
    logs.push_back((g0.inverse() * g).log());
  }
  liex::Twist<double> mean = liex::Twist<double>::Zero();
  for (const auto& l : logs) mean += l;
  mean /= n;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& l : logs) cov += (l - mean) * (l - mean).transpose();
  cov /= (n - 1);
  const Eigen::Matrix<double, 6, 6> expected = k * delta * c;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(mean(i), 0.0, 4.5 * std::sqrt(expected(i, i) / n)) << "mean " << i;
    for (int j = 0; j < 6; ++j) {
      const double se = std::sqrt((expected(i, i) * expected(j, j) + expected(i, j) * expected(i, j)) / n);
      EXPECT_NEAR(cov(i, j), expected(i, j), 4.5 * se + 0.01 * std::sqrt(expected(i, i) * expected(j, j)))
          << "entry " << i << "," << j;
    }
  }
}

TEST(Brownian, SingularCovarianceFreezesDofs) {
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  c(2, 2) = 0.1;  // yaw only
  c(3, 3) = 4.0;  // x only
  c(4, 4) = 4.0;  // y only
  const liex::BrownianMotionSE3<double> motion(c, 0.1);
  liex::Rng rng(3);
  liex::SE3d g;
  for (int s = 0; s < 100; ++s) g = motion.step(g, rng);
  const auto xi = g.log();
  EXPECT_NEAR(xi(0), 0.0, 1e-12);
  EXPECT_NEAR(xi(1), 0.0, 1e-12);
  EXPECT_NEAR(xi(5), 0.0, 1e-12);
  EXPECT_GT(std::abs(xi(2)) + std::abs(xi(3)) + std::abs(xi(4)), 0.0);
}

TEST(Brownian, GeodesicInterpolationBetweenSamples) {
  const liex::BrownianMotionSE3<double> motion(test_covariance(), 0.04);
  liex::Rng rng(11);
  const liex::BrownianPath<double> path(motion, liex::SE3d(), 25, rng);
  ASSERT_EQ(path.steps(), 25);
  // At sample times the path passes through its samples; in between, it lies on the
  // one-parameter subgroup through g(kδ) with direction ξₖ (Eq. brownianMotionGeodesic).
  for (int k = 0; k <= 25; ++k)
    EXPECT_TRUE(path.at(k * 0.04).is_approx(path.samples()[k], 1e-12, 1e-12)) << k;
  for (int k = 0; k < 25; ++k) {
    const double tau = 0.013;
    const liex::SE3d mid = path.at(k * 0.04 + tau);
    const liex::Twist<double> rel = (path.samples()[k].inverse() * mid).log();
    const liex::Twist<double> expected = tau / std::sqrt(0.04) * path.increments()[k];
    EXPECT_LT((rel - expected).norm(), 1e-10);
  }
}

TEST(Brownian, SameSeedSamePath) {
  const liex::BrownianMotionSE3<double> motion(test_covariance(), 0.04);
  liex::Rng a(42), b(42), c(43);
  const liex::BrownianPath<double> pa(motion, liex::SE3d(), 50, a), pb(motion, liex::SE3d(), 50, b),
      pc(motion, liex::SE3d(), 50, c);
  EXPECT_EQ(pa.samples().back().matrix(), pb.samples().back().matrix());
  EXPECT_NE(pa.samples().back().matrix(), pc.samples().back().matrix());
}

TEST(Brownian, RejectsBadParameters) {
  EXPECT_THROW(liex::BrownianMotionSE3<double>(test_covariance(), 0.0), std::invalid_argument);
  Eigen::Matrix<double, 6, 6> neg = -Eigen::Matrix<double, 6, 6>::Identity();
  EXPECT_THROW(liex::BrownianMotionSE3<double>(neg, 0.1), std::invalid_argument);
  Eigen::Matrix<double, 6, 6> asym = Eigen::Matrix<double, 6, 6>::Identity();
  asym(0, 1) = 0.5;
  EXPECT_THROW(liex::BrownianMotionSE3<double>(asym, 0.1), std::invalid_argument);
}

}  // namespace

// The covariance factor is the symmetric square root: a diagonal C = diag(σ²) draws ξᵢ = σᵢ zᵢ, the
// i-th normal of the stream scaled (whatever order the eigenvalues come in, here not ascending).
TEST(Brownian, DiagonalCovarianceScalesEachNormal) {
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 0.03, 0.03, 0.10, 2.5, 2.5, 1.0;
  const liex::BrownianMotionSE3<double> bm(Eigen::Matrix<double, 6, 6>(sigma.cwiseAbs2().asDiagonal()), 1.0);
  liex::Rng a(5), b(5);
  for (int it = 0; it < 20; ++it) {
    const liex::Twist<double> xi = bm.sample_increment(a);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(xi(i), sigma(i) * liex::standard_normal<double>(b), 1e-15 * sigma(i));
  }
}
