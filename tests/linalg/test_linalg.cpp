// liex's small dense solvers (include/liex/linalg/) against Eigen's general decompositions, which
// serve as the independent reference: Jacobi eigen-decomposition vs SelfAdjointEigenSolver, Horn's
// rotation fit vs the SVD polar factor, the two-direction rotation vs Quaternion::FromTwoVectors,
// Cholesky vs LLT. Random, degenerate (repeated / zero eigenvalues, rank-deficient) and NaN inputs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <liex/linalg/cholesky.hpp>
#include <liex/linalg/rotation_fit.hpp>
#include <liex/linalg/symmetric_eigen.hpp>

namespace {

template <int N>
Eigen::Matrix<double, N, N> random_symmetric(std::mt19937_64& rng, int zero_rows = 0) {
  std::normal_distribution<double> z;
  Eigen::Matrix<double, N, N> b;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) b(i, j) = z(rng);
  Eigen::Matrix<double, N, N> a = b * b.transpose();
  for (int r = 0; r < zero_rows; ++r) {
    a.row(r).setZero();
    a.col(r).setZero();
  }
  return a;
}

template <int N>
void check_eigen(const Eigen::Matrix<double, N, N>& a, double tol) {
  const auto e = liex::symmetric_eigen<double, N>(a);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> ref(a);
  const double scale = std::max(1.0, a.norm());
  EXPECT_LE((e.values - ref.eigenvalues()).norm(), tol * scale);
  for (int k = 1; k < N; ++k) EXPECT_LE(e.values(k - 1), e.values(k));
  EXPECT_LE((e.vectors.transpose() * e.vectors - Eigen::Matrix<double, N, N>::Identity()).norm(), tol);
  EXPECT_LE((e.vectors * e.values.asDiagonal() * e.vectors.transpose() - a).norm(), tol * scale);
}

Eigen::Matrix3d svd_polar_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
  return u * v.transpose();
}

}  // namespace

TEST(SymmetricEigen, MatchesEigenOnRandomMatrices) {
  std::mt19937_64 rng(7);
  for (int it = 0; it < 200; ++it) {
    check_eigen<3>(random_symmetric<3>(rng), 1e-12);
    check_eigen<4>(random_symmetric<4>(rng), 1e-12);
    check_eigen<6>(random_symmetric<6>(rng, it % 3), 1e-12);  // also singular (zero rows)
  }
}

TEST(SymmetricEigen, RepeatedAndZeroEigenvalues) {
  check_eigen<3>(Eigen::Matrix3d::Identity(), 1e-15);
  check_eigen<3>(Eigen::Matrix3d::Zero(), 1e-15);
  check_eigen<6>(Eigen::Matrix<double, 6, 6>::Identity() * 4.0, 1e-15);
  // Rotated diag(1, 1, 5): a repeated eigenvalue in a non-axis basis.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  check_eigen<3>(Eigen::Matrix3d(r * Eigen::Vector3d(1, 1, 5).asDiagonal() * r.transpose()), 1e-14);
  // Tiny eigenvalue next to a large one: absolute accuracy relative to the norm.
  check_eigen<3>(Eigen::Matrix3d(r * Eigen::Vector3d(1e-12, 1, 1e6).asDiagonal() * r.transpose()), 1e-13);
}

TEST(SymmetricEigen, FloatIsComputedInDouble) {
  std::mt19937_64 rng(3);
  const Eigen::Matrix3d a = random_symmetric<3>(rng);
  const auto ef = liex::symmetric_eigen<float, 3>(a.cast<float>());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(a);
  EXPECT_LE((ef.values.cast<double>() - ref.eigenvalues()).norm(), 1e-5 * a.norm());
}

TEST(SymmetricEigen, NaNInGivesNaNOut) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(1, 2) = a(2, 1) = std::numeric_limits<double>::quiet_NaN();
  const auto e = liex::symmetric_eigen<double, 3>(a);
  EXPECT_TRUE(e.values.array().isNaN().all());
  EXPECT_TRUE(e.vectors.array().isNaN().all());
}

TEST(RotationFit, NearestRotationMatchesSvdPolarFactor) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  for (int it = 0; it < 500; ++it) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 9; ++i) m(i) = z(rng);
    const Eigen::Matrix3d got = liex::rotation_maximising_trace<double>(Eigen::Matrix3d(m.transpose())).toRotationMatrix();
    EXPECT_LE((got - svd_polar_rotation(m)).norm(), 1e-10) << m;
    EXPECT_NEAR(got.determinant(), 1.0, 1e-12);
  }
}

TEST(RotationFit, RecoversTheRotationOfPointSets) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z;
  for (int it = 0; it < 100; ++it) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(z(rng), z(rng), z(rng), z(rng)).normalized();
    const Eigen::Matrix3d r = q.toRotationMatrix();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();  // Σ a bᵀ with b = R a; 3 points (rank 2) or more
    const int n = 3 + it % 4;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d a(z(rng), z(rng), k == 2 && n == 3 ? 0.0 : z(rng));
      h += a * (r * a).transpose();
    }
    const Eigen::Matrix3d got = liex::rotation_maximising_trace<double>(h).toRotationMatrix();
    EXPECT_LE((got - r).norm(), 1e-10);
  }
  // Planar points (H of rank 2) still give the unique proper rotation.
  const Eigen::Matrix3d r = Eigen::AngleAxisd(2.5, Eigen::Vector3d(0.3, -1, 0.2).normalized()).toRotationMatrix();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(-1, -1, 0)})
    h += a * (r * a).transpose();
  EXPECT_LE((liex::rotation_maximising_trace<double>(h).toRotationMatrix() - r).norm(), 1e-12);
  // Near a half turn (the quaternion's w ≈ 0) and NaN.
  const Eigen::Matrix3d half = Eigen::AngleAxisd(std::numbers::pi - 1e-9, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  EXPECT_LE((liex::rotation_maximising_trace<double>(Eigen::Matrix3d(half.transpose())).toRotationMatrix() - half).norm(), 1e-12);
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(liex::rotation_maximising_trace<double>(bad).w()));
}

TEST(RotationFit, QuaternionBetweenMatchesEigen) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> z;
  for (int it = 0; it < 500; ++it) {
    const Eigen::Vector3d a(z(rng), z(rng), z(rng)), b(z(rng), z(rng), z(rng));
    const Eigen::Matrix3d got = liex::quaternion_between<double>(a, b).toRotationMatrix();
    // Near-opposite pairs are ill-conditioned for both formulas: agreement to 1e-10, and ours maps
    // a onto b and turns about a ⟂ b by the angle between them (the smallest rotation).
    EXPECT_LE((got - Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix()).norm(), 1e-10);
    EXPECT_LE((got * a.normalized() - b.normalized()).norm(), 1e-12);
    const Eigen::AngleAxisd aa(got);
    EXPECT_NEAR(aa.angle(), std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)), 1e-7);
  }
  // Opposite directions: a half turn taking a to b about an axis ⟂ a.
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1, -2, 0.5)}) {
    const Eigen::Quaterniond q = liex::quaternion_between<double>(a, Eigen::Vector3d(-2.0 * a));
    EXPECT_LE((q * a.normalized() + a.normalized()).norm(), 1e-12);
    EXPECT_NEAR(q.w(), 0.0, 1e-15);
  }
  // Same direction: identity; a zero vector: identity; NaN: NaN.
  EXPECT_LE((liex::quaternion_between<double>(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, 4, 6)).coeffs() -
             Eigen::Quaterniond::Identity().coeffs()).norm(), 1e-15);
  EXPECT_EQ(liex::quaternion_between<double>(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()).w(), 1.0);
  EXPECT_TRUE(std::isnan(liex::quaternion_between<double>(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitX()).w()));
}

TEST(DenseCholesky, SolvesLikeEigenLlt) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> z;
  liex::DenseCholesky<double> chol(1);
  for (int n : {1, 2, 5, 13, 28}) {
    Eigen::MatrixXd b(n, n);
    for (int i = 0; i < n * n; ++i) b(i) = z(rng);
    const Eigen::MatrixXd a = b * b.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd rhs(n), x;
    for (int i = 0; i < n; ++i) rhs(i) = z(rng);
    ASSERT_TRUE(chol.compute(a));
    chol.solve(rhs, x);
    const Eigen::VectorXd ref = a.llt().solve(rhs);
    EXPECT_LE((x - ref).norm(), 1e-9 * std::max(1.0, ref.norm())) << n;
  }
}

TEST(DenseCholesky, RejectsIndefiniteAndNaNMatrices) {
  liex::DenseCholesky<double> chol(2);
  Eigen::MatrixXd a(2, 2);
  a << 1, 2, 2, 1;  // eigenvalues 3, −1
  EXPECT_FALSE(chol.compute(a));
  Eigen::VectorXd x, rhs = Eigen::VectorXd::Ones(2);
  chol.solve(rhs, x);
  EXPECT_TRUE(x.array().isNaN().all());
  a << 1, 0, 0, std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(chol.compute(a));
}
