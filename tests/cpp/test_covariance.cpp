// Covariance hygiene (filter/covariance.hpp): the repair leaves a positive definite P alone however badly
// its coordinates are scaled, repairs an indefinite or numerically singular one so that every Cholesky of
// it succeeds with pivots well above round-off, keeps the variances of well-known coordinates, and maps
// the measurement noise through a model's residual map.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cstdio>
#include <random>

#include "tse3gnc/filter/covariance.hpp"

namespace {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

Mat12 random_spd(std::mt19937_64& rng, const Vec12& sigma) {
  std::normal_distribution<double> n01;
  Mat12 A;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) A(i, j) = n01(rng);
  const Mat12 C = A * A.transpose() / 12.0 + 0.05 * Mat12::Identity();  // well-conditioned correlation
  const Vec12 s = C.diagonal().cwiseSqrt().cwiseInverse().cwiseProduct(sigma);
  return s.asDiagonal() * C * s.asDiagonal();
}

/// The filters' repair with their default floors.
bool repair(Mat12& P) {
  return tse3gnc::filter::repair_covariance<double, 12>(P, 1e-12, 1e-300);
}

/// Smallest eigenvalue of the correlation matrix of P (the scale-free measure of definiteness), in long
/// double from the double P.
double min_corr_eig(const Mat12& P) {
  using MatL = Eigen::Matrix<long double, 12, 12>;
  const MatL Pl = P.cast<long double>();
  const Eigen::Matrix<long double, 12, 1> s = Pl.diagonal().cwiseSqrt().cwiseInverse();
  return static_cast<double>(Eigen::SelfAdjointEigenSolver<MatL>(MatL(s.asDiagonal() * Pl * s.asDiagonal()))
                                 .eigenvalues()
                                 .minCoeff());
}

// Lower triangle, row by row: the P an invariant EKF produced from a diverged 10 s step (found by the
// hypothesis suite): all Cholesky pivots of its correlation matrix >= 3e-12, yet not positive definite.
constexpr double kBadLower[78] = {
    3611471888812.959,       553782028803.96179,      87918745601.978058,      -2599660460406.0649,
    -451343772913.49036,     2798487047815.7632,      917493776458.30322,      -309215228986.89642,
    7199985983711.0527,      8.7381830612407214e+18,  148835006835.32059,      -61675483177.294632,
    1369079675116.7683,      1.563986105048331e+18,   2.8356305407802102e+17,  -1672954253697.2693,
    652488388916.17603,      -14703798612299.83,      -1.2903754939591397e+19, -2.3433401011561846e+18,
    1.9416600409678221e+19,  -33951275739.723076,     -5927576285.6958961,     34738801418.211975,
    161026393576.86578,      30525967777.584415,      -286573962004.06476,     4486997299.481307,
    -7014466554.9131718,     -1226124582.1382451,     7222418013.5961723,      33417043919.247398,
    6292885709.550807,       -58732575835.67485,      852588369.96325445,      168258798.37921342,
    48331185567.26181,       8393080235.5767546,      -49683288724.824081,     -197177958529.2113,
    -37224599257.18306,      355278464185.96582,      -4170011487.0833445,     -853134061.19632971,
    4573971368.1428232,      6277715816717214,        -479064852279864.94,     20855952571555088,
    1.9068655516678528e+18,  3.3878772211004166e+17,  -2.9110578868546319e+18, 196952536089348,
    42140649403745.648,      -297792311413556.88,     7.059027112482852e+20,   -52377695224007272,
    4872028275133964,        -1.8925852912649715e+17, -1.6903890130781384e+18, -3.1881784330122438e+17,
    3.5474255164035236e+18,  -2028833317767803.2,     -430240637692621.75,     2944690250929157.5,
    -6.3025551169654002e+21, 5.6318005972484596e+22,  -2436046325620075,       361322022170574.94,
    -11150171136794928,      -1.1280983355400847e+18, -2.2019583466107322e+17, 1.8810130194484844e+18,
    -153716927864517.72,     -32117283818895.043,     207788348213408.56,      -3.5732557702743805e+20,
    3.1940227245885211e+21,  1.8173734941543363e+20};

}  // namespace

TEST(Covariance, BadlyScaledPositiveDefiniteIsLeftAlone) {
  // A star tracker's 5e-6 rad beside 100 m and 1e-6 rad/s: P spans 1e-12 .. 1e4; nothing to repair.
  std::mt19937_64 rng(1);
  Vec12 sigma;
  sigma << Eigen::Vector3d::Constant(5e-6), Eigen::Vector3d::Constant(100), Eigen::Vector3d::Constant(1e-6),
      Eigen::Vector3d::Constant(0.05);
  for (int k = 0; k < 50; ++k) {
    Mat12 P = random_spd(rng, sigma);
    const Mat12 P0 = P;
    EXPECT_FALSE(repair(P));
    EXPECT_EQ((P - P0).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(Covariance, IndefiniteOrSingularIsRepairedScaleFree) {
  // P = S C S with C of unit-ish diagonal whose smallest eigenvalue is 0, -1e-14 or -0.3 (singular to
  // round-off, barely indefinite, clearly indefinite) and standard deviations S from 1e-8 to 1e8.
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01;
  const double defects[3] = {0.0, -1e-14, -0.3};
  double worst_pivot = 1, worst_excess = 0, naive_small_var = 0;
  int repaired = 0;
  for (int k = 0; k < 150; ++k) {
    Mat12 A;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) A(i, j) = n01(rng);
    const Mat12 Q = Eigen::HouseholderQR<Mat12>(A).householderQ();
    Vec12 e;
    for (int i = 0; i < 12; ++i) e(i) = 0.2 + 2 * u01(rng);
    e(0) = defects[k % 3];
    const Mat12 C = Q * e.asDiagonal() * Q.transpose();
    Vec12 sigma;
    for (int i = 0; i < 12; ++i) sigma(i) = std::pow(10.0, -8 + 16 * u01(rng));
    Mat12 P = sigma.asDiagonal() * C * sigma.asDiagonal();
    tse3gnc::filter::symmetrize(P);
    Mat12 naive = P;
    const Vec12 d0 = P.diagonal();
    repaired += repair(P) ? 1 : 0;
    worst_pivot = std::min(worst_pivot, min_corr_eig(P));
    // P's own Cholesky succeeds (an eigensolver cannot tell: its absolute error ~1e-16 * 1e16 swamps the
    // small eigenvalues; the factorization is scaling-equivariant and can).
    EXPECT_EQ(Eigen::LLT<Mat12>(P).info(), Eigen::Success);
    // Each variance grows by at most the defect it repairs: C_ii -> C_ii + at most (|e_min| + floor), the
    // floor being 2 N 1e-12 times lambda_max(C) <= 4.
    const Vec12 growth = (P.diagonal() - d0).cwiseQuotient(d0).cwiseProduct(C.diagonal());
    worst_excess = std::max(worst_excess, growth.maxCoeff() / (std::abs(e(0)) + 24e-12 * 4));
    // Negative control: flooring P's own eigenvalues at 1e-12 of the largest inflates the smallest
    // variance by orders of magnitude (the floor is ~1e-12 * 1e16).
    Eigen::SelfAdjointEigenSolver<Mat12> es(naive);
    Vec12 ev = es.eigenvalues().cwiseMax(1e-12 * es.eigenvalues().cwiseAbs().maxCoeff());
    naive = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    int imin = 0;
    d0.minCoeff(&imin);
    naive_small_var = std::max(naive_small_var, naive(imin, imin) / d0(imin));
  }
  std::printf(
      "repaired %d of 150; min correlation eigenvalue after %.2e; variance growth / defect <= %.2f; "
      "naive eigenvalue floor: smallest variance x %.1e\n",
      repaired, worst_pivot, worst_excess, naive_small_var);
  EXPECT_EQ(repaired, 150);
  EXPECT_GT(worst_pivot, 1e-12);
  EXPECT_LT(worst_excess, 1.01);
  EXPECT_GT(naive_small_var, 1e3);
}

TEST(Covariance, LargeCholeskyPivotsDoNotMeanPositiveDefinite) {
  // Regression: the pivot test passed this P, which no Cholesky of P itself survives; the bound on
  // trace(C^-1) repairs it.
  Mat12 P;
  for (int i = 0, k = 0; i < 12; ++i)
    for (int j = 0; j <= i; ++j, ++k) P(i, j) = P(j, i) = kBadLower[k];
  EXPECT_LT(min_corr_eig(P), 1e-13);
  EXPECT_NE(Eigen::LLT<Mat12>(P).info(), Eigen::Success);
  EXPECT_TRUE(repair(P));
  EXPECT_EQ(Eigen::LLT<Mat12>(P).info(), Eigen::Success);
  EXPECT_GT(min_corr_eig(P), 1e-12);
  Mat12 again = P;
  EXPECT_FALSE(repair(again));  // repaired once, accepted from then on (no repair every step)
}

TEST(Covariance, NonPositiveDiagonalFallsBackToTheEigenvalueFloor) {
  Mat12 P = Mat12::Identity();
  P(3, 3) = -2;
  P(0, 0) = 0;
  EXPECT_TRUE(repair(P));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat12>(P).eigenvalues().minCoeff(), 0.0);
  EXPECT_TRUE(P.allFinite());
}

TEST(Covariance, InnovationNisIsTheQuadraticFormAndNeverNaN) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n01;
  Vec12 sigma;
  for (int i = 0; i < 12; ++i) sigma(i) = std::pow(10.0, 3 * n01(rng));
  const Mat12 S = random_spd(rng, sigma);
  const Eigen::LLT<Mat12> llt(S);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    Vec12 r;
    for (int i = 0; i < 12; ++i) r(i) = n01(rng) * sigma(i);
    const double ref = r.dot(llt.solve(r));
    worst = std::max(worst, std::abs(tse3gnc::filter::innovation_nis(llt, r) - ref) / ref);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(tse3gnc::filter::innovation_nis(llt, Vec12(Vec12::Zero())), 0.0);
  // An absurd but finite innovation (a sensor's +-1e308): the quadratic form overflows to inf - inf = NaN,
  // the NIS saturates to +inf (or a huge finite value), so a gate rejects it.
  Vec12 r = Vec12::Constant(1e-16);
  r(2) = 1e308;
  r(8) = -1e308;
  r(5) = 1e16;
  const double naive = r.dot(llt.solve(r));
  const double nis = tse3gnc::filter::innovation_nis(llt, r);
  std::printf("absurd innovation: r . S^-1 r = %g, innovation_nis = %g\n", naive, nis);
  EXPECT_FALSE(std::isnan(nis));
  EXPECT_GT(nis, 1e300);
}
