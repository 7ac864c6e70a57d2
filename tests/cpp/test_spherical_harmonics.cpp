// Spherical-harmonic gravity: degree 2 against Degree2, a homogeneous ellipsoid's exact degree-4 expansion
// against ExactEllipsoid (error falling as the first omitted degree predicts), finite-difference derivatives,
// Laplace's equation, normalized vs unnormalized input, and the coefficient-file reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "test_random.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/gravity/sh_file.hpp"
#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;
using Mat = Eigen::MatrixXd;
using SH = SphericalHarmonics<double, 16>;

namespace {

// Independent normalization via lgamma (the header multiplies the factorial ratio out).
double norm_factor(int n, int m) {
  return std::sqrt((m == 0 ? 1.0 : 2.0) * (2 * n + 1) *
                   std::exp(std::lgamma(n - m + 1.0) - std::lgamma(n + m + 1.0)));
}

// Exact unnormalized coefficients of a homogeneous ellipsoid to degree 4 (R = reference radius), from the
// volume moments E[x^2i y^2j z^2k] = a^2i b^2j c^2k 3 (2i-1)!!(2j-1)!!(2k-1)!!/(2(i+j+k)+3)!!:
// C20 = (2c^2-a^2-b^2)/(10R^2), C22 = (a^2-b^2)/(20R^2),
// C40 = 3(3a^4+3b^4+8c^4+2a^2b^2-8a^2c^2-8b^2c^2)/(280R^4), C42 = (a^2-b^2)(2c^2-a^2-b^2)/(280R^4),
// C44 = (a^2-b^2)^2/(2240R^4).
void ellipsoid_coefficients(double a, double b, double c, double R, int N, Mat& C, Mat& S) {
  C = Mat::Zero(N + 1, N + 1);
  S = Mat::Zero(N + 1, N + 1);
  const double a2 = a * a, b2 = b * b, c2 = c * c, R2 = R * R, R4 = R2 * R2;
  C(0, 0) = 1;
  C(2, 0) = (2 * c2 - a2 - b2) / (10 * R2);
  C(2, 2) = (a2 - b2) / (20 * R2);
  if (N >= 4) {
    C(4, 0) =
        3 * (3 * a2 * a2 + 3 * b2 * b2 + 8 * c2 * c2 + 2 * a2 * b2 - 8 * a2 * c2 - 8 * b2 * c2) / (280 * R4);
    C(4, 2) = (a2 - b2) * (2 * c2 - a2 - b2) / (280 * R4);
    C(4, 4) = (a2 - b2) * (a2 - b2) / (2240 * R4);
  }
}

double rel(double x, double ref) {
  return std::abs(x - ref) / std::abs(ref);
}

// Least-squares slope of log(err) against log(r).
double slope(const std::vector<double>& r, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const double x = std::log(r[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

SH random_field(int N, unsigned seed, bool normalized_out, Mat* Cn = nullptr, Mat* Sn = nullptr) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Mat C = Mat::Zero(N + 1, N + 1), S = Mat::Zero(N + 1, N + 1);
  C(0, 0) = 1;
  for (int n = 1; n <= N; ++n)
    for (int m = 0; m <= n; ++m) {
      C(n, m) = 0.05 * u(rng) / n;
      if (m > 0) S(n, m) = 0.05 * u(rng) / n;
    }
  if (Cn) *Cn = C;
  if (Sn) *Sn = S;
  return SH(5.2, 300.0, C, S, normalized_out);
}

}  // namespace

TEST(SphericalHarmonics, Degree2MatchesDegree2Field) {
  const double mu = 5.2, R = 282.5, c20 = -0.0279809, c22 = 0.0051688;
  Degree2<double> d2(mu, c20, c22, R);
  Mat C = Mat::Zero(3, 3), S = Mat::Zero(3, 3);
  C(0, 0) = 1, C(2, 0) = c20, C(2, 2) = c22;
  SH sh(mu, R, C, S, false);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  double eu = 0, ea = 0, eh = 0;
  for (int k = 0; k < 200; ++k) {
    Vec3<double> x = tse3gnc_test::draw<3>(g, rng);
    x *= R * (1.05 + 6.0 * k / 200.0) / x.norm();
    eu = std::max(eu, rel(sh.potential(x), d2.potential(x)));
    ea = std::max(ea, (sh.acceleration(x) - d2.acceleration(x)).norm() / d2.acceleration(x).norm());
    eh = std::max(eh, (sh.hessian(x) - d2.hessian(x)).norm() / d2.hessian(x).norm());
  }
  // Poles and the equator's axes too (no latitude/longitude singularity in the Cartesian recursion).
  for (const Vec3<double>& x : {Vec3<double>(0, 0, 400), Vec3<double>(0, 0, -350), Vec3<double>(500, 0, 0),
                                Vec3<double>(0, -420, 0)}) {
    eu = std::max(eu, rel(sh.potential(x), d2.potential(x)));
    ea = std::max(ea, (sh.acceleration(x) - d2.acceleration(x)).norm() / d2.acceleration(x).norm());
    eh = std::max(eh, (sh.hessian(x) - d2.hessian(x)).norm() / d2.hessian(x).norm());
  }
  std::printf("FIGURE sh_vs_degree2 max_rel U %.3g a %.3g H %.3g\n", eu, ea, eh);
  EXPECT_LT(eu, 1e-14);
  EXPECT_LT(ea, 1e-14);
  EXPECT_LT(eh, 1e-14);
}

TEST(SphericalHarmonics, EllipsoidDegree4ErrorFallsAsFirstOmittedDegree) {
  // A strongly triaxial ellipsoid, so that the omitted degree-6 terms are well above round-off at 8 R.
  const double mu = 5.2, a = 300, b = 200, c = 150;
  ExactEllipsoid<double> ex(mu, a, b, c);
  const Vec3<double> dir = Vec3<double>(0.6, -0.5, 0.62).normalized();
  for (int N : {2, 4}) {
    Mat C, S;
    ellipsoid_coefficients(a, b, c, a, N, C, S);
    SH sh(mu, a, C, S, false);
    std::vector<double> rs, eu, ea, eh;
    for (int k = 0; k <= 12; ++k) {
      const double r = a * 2.0 * std::pow(4.0, k / 12.0);  // 2 R .. 8 R
      const Vec3<double> x = r * dir;
      rs.push_back(r);
      eu.push_back(std::abs(sh.potential(x) - ex.potential(x)));
      ea.push_back((sh.acceleration(x) - ex.acceleration(x)).norm());
      eh.push_back((sh.hessian(x) - ex.hessian(x)).norm());
    }
    const double su = slope(rs, eu), sa = slope(rs, ea), shs = slope(rs, eh);
    std::printf(
        "FIGURE sh_ellipsoid degree %d slopes U %.3f a %.3f H %.3f (expected %d %d %d); rel U err at 2R "
        "%.3g\n",
        N, su, sa, shs, -(N + 3), -(N + 4), -(N + 5), eu[0] / ex.potential(rs[0] * dir));
    // First omitted degree is N + 2: U error ~ r^-(N+3), a ~ r^-(N+4), H ~ r^-(N+5).
    EXPECT_NEAR(su, -(N + 3), 0.3);
    EXPECT_NEAR(sa, -(N + 4), 0.3);
    EXPECT_NEAR(shs, -(N + 5), 0.3);
  }
}

TEST(SphericalHarmonics, DerivativesMatchFiniteDifferences) {
  const SH sh = random_field(10, 3, false);
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (int k = 0; k < 20; ++k) {
    Vec3<double> x = tse3gnc_test::draw<3>(g, rng);
    x *= 300.0 * (1.3 + 0.1 * k) / x.norm();
    const double h = 1e-3 * x.norm();
    Vec3<double> ga;
    Mat3<double> gh;
    for (int i = 0; i < 3; ++i) {
      Vec3<double> e = Vec3<double>::Zero();
      e(i) = h;
      // Fourth-order central differences.
      ga(i) = (-sh.potential(x + 2 * e) + 8 * sh.potential(x + e) - 8 * sh.potential(x - e) +
               sh.potential(x - 2 * e)) /
              (12 * h);
      gh.col(i) = (-sh.acceleration(x + 2 * e) + 8 * sh.acceleration(x + e) - 8 * sh.acceleration(x - e) +
                   sh.acceleration(x - 2 * e)) /
                  (12 * h);
    }
    const Vec3<double> a = sh.acceleration(x);
    const Mat3<double> H = sh.hessian(x);
    EXPECT_LT((a - ga).norm(), 1e-8 * a.norm()) << k;
    EXPECT_LT((H - gh).norm(), 1e-7 * H.norm()) << k;
    EXPECT_LT((H - H.transpose()).norm(), 1e-14 * H.norm());
    EXPECT_LT(std::abs(H.trace()), 1e-13 * H.norm());  // Laplace outside the body
    // evaluate with all outputs at once agrees with the single-output calls.
    double U;
    Vec3<double> a2;
    Mat3<double> H2;
    sh.evaluate(x, &U, &a2, &H2);
    EXPECT_EQ(U, sh.potential(x));
    EXPECT_EQ(a2, a);
    EXPECT_EQ(H2, H);
  }
}

TEST(SphericalHarmonics, NormalizedAndUnnormalizedGiveSameField) {
  Mat Cn, Sn;
  const SH norm = random_field(12, 5, true, &Cn, &Sn);
  Mat Cu = Cn, Su = Sn;
  for (int n = 0; n <= 12; ++n)
    for (int m = 0; m <= n; ++m) Cu(n, m) *= norm_factor(n, m), Su(n, m) *= norm_factor(n, m);
  const SH unn(5.2, 300.0, Cu, Su, false);
  const Vec3<double> x(250, -310, 170);
  EXPECT_LT(rel(norm.potential(x), unn.potential(x)), 1e-14);
  EXPECT_LT((norm.acceleration(x) - unn.acceleration(x)).norm(), 1e-13 * unn.acceleration(x).norm());
  EXPECT_LT((norm.hessian(x) - unn.hessian(x)).norm(), 1e-13 * unn.hessian(x).norm());
  // A known value: Cbar20 = C20/sqrt(5).
  EXPECT_NEAR(sh_normalization(2, 0), std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(sh_normalization(2, 2), std::sqrt(5.0 / 12.0), 1e-15);
}

TEST(SphericalHarmonics, InsideAndArguments) {
  const SH sh = random_field(4, 1, false);
  EXPECT_TRUE(sh.inside(Vec3<double>(100, 100, 100)));
  EXPECT_FALSE(sh.inside(Vec3<double>(300, 10, 0)));
  Mat C = Mat::Zero(3, 3), S = Mat::Zero(3, 3);
  C(0, 0) = 1;
  EXPECT_THROW(SH(-1.0, 1.0, C, S, false), std::invalid_argument);
  EXPECT_THROW(SH(1.0, 0.0, C, S, false), std::invalid_argument);
  EXPECT_THROW(SH(1.0, 1.0, C, Mat::Zero(2, 2), false), std::invalid_argument);
  EXPECT_THROW(SH(1.0, 1.0, Mat::Zero(3, 3), S, false), std::invalid_argument);  // C00 != 1
  EXPECT_THROW(SH(1.0, 1.0, Mat::Identity(18, 18), Mat::Zero(18, 18), false),
               std::invalid_argument);  // > Nmax
}

TEST(SphericalHarmonics, FileReader) {
  const std::string path = ::testing::TempDir() + "/sh_test_coeffs.txt";
  {
    std::ofstream f(path);
    f.precision(17);
    f << "# test file\nr_ref 282.5\nmu, 5.2\nnormalized 1\n";
    f << "2 0 " << -0.0279809 / std::sqrt(5.0) << " 0.0\n";
    f << "2 2 " << 0.0051688 / std::sqrt(5.0 / 12.0) << " 0.0 1e-9 1e-9\n";
  }
  const auto sh = load_spherical_harmonics<double, 16>(path);
  EXPECT_EQ(sh.degree(), 2);
  EXPECT_DOUBLE_EQ(sh.mu(), 5.2);
  EXPECT_DOUBLE_EQ(sh.r_ref(), 282.5);
  Degree2<double> d2(5.2, -0.0279809, 0.0051688, 282.5);
  const Vec3<double> x(400, 200, -300);
  EXPECT_LT(rel(sh.potential(x), d2.potential(x)), 1e-14);
  EXPECT_LT((sh.hessian(x) - d2.hessian(x)).norm(), 1e-13 * d2.hessian(x).norm());
  // Truncation.
  EXPECT_EQ(read_sh_file(path, 0).degree(), 0);
  // Bad files name the problem.
  {
    std::ofstream f(path);
    f << "mu 5.2\nnormalized 0\n2 0 0.1 0\n";
  }
  try {
    read_sh_file(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_ref"), std::string::npos);
  }
  {
    std::ofstream f(path);
    f << "r_ref 1\nmu 5.2\nnormalized 0\n2 3 0.1 0\n";
  }
  EXPECT_THROW(read_sh_file(path), std::invalid_argument);
  EXPECT_THROW(read_sh_file(path + ".missing"), std::invalid_argument);
}

TEST(SphericalHarmonics, InsideTheGravityModelVariant) {
  Mat C = Mat::Zero(3, 3), S = Mat::Zero(3, 3);
  C(0, 0) = 1, C(2, 0) = -0.03, C(2, 2) = 0.005;
  const SphericalHarmonics<double> sh(5.2, 282.5, C, S, false);
  const Model<double> m(sh);
  const Vec3<double> x(400, -100, 250);
  EXPECT_EQ(m.potential(x), sh.potential(x));
  EXPECT_EQ(m.acceleration(x), sh.acceleration(x));
  EXPECT_EQ(m.mu(), 5.2);
  EXPECT_TRUE(m.inside(Vec3<double>(100, 0, 0)));
}
