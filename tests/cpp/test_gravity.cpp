// Gravity fields: derivatives by finite differences, Carlson's integrals against published values,
// the exact ellipsoid against a brute-force volume integral and its far-field limits, and the degree-2
// field of an ellipsoid against the exact field (difference ~ r^-4).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tse3gnc/dynamics/gravity/carlson.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;

namespace {

constexpr double kMu = 5.2;  // Bennu (docs/design.md section 9)
constexpr double kA = 282.5, kB = 267.5, kC = 254.0;

const std::vector<Vec3<double>>& test_points() {
  static const std::vector<Vec3<double>> pts = {{1000.0, 0.0, 0.0},         {0.0, 0.0, 1000.0},
                                                {400.0, -300.0, 250.0},     {-350.0, 120.0, 80.0},
                                                {1600.0, -1300.0, -1000.0}, {20.0, 500.0, -30.0}};
  return pts;
}

template <class Field>
void check_derivatives(const Field& f, const Vec3<double>& x, double rel_step = 1e-4) {
  // Central differences with a step h: truncation ~ (h/r)^2 relative, round-off ~ eps |U| / h.
  const double h = rel_step * x.norm();
  const Vec3<double> a = f.acceleration(x);
  const Mat3<double> H = f.hessian(x);
  Vec3<double> a_fd;
  Mat3<double> H_fd;
  for (int i = 0; i < 3; ++i) {
    Vec3<double> d = Vec3<double>::Zero();
    d(i) = h;
    a_fd(i) = (f.potential(x + d) - f.potential(x - d)) / (2 * h);
    H_fd.col(i) = (f.acceleration(x + d) - f.acceleration(x - d)) / (2 * h);
  }
  EXPECT_LT((a - a_fd).norm(), 1e-6 * a.norm()) << x.transpose();
  EXPECT_LT((H - H_fd).norm(), 1e-6 * H.norm()) << x.transpose();
  EXPECT_LT((H - H.transpose()).norm(), 1e-14 * H.norm());
  // Outside the mass every field is harmonic.
  EXPECT_LT(std::abs(H.trace()), 1e-13 * H.norm()) << x.transpose();
  // evaluate() with all outputs equals the single-output calls.
  double U;
  Vec3<double> a2;
  Mat3<double> H2;
  f.evaluate(x, &U, &a2, &H2);
  EXPECT_EQ(U, f.potential(x));
  EXPECT_EQ(a2, a);
  EXPECT_EQ(H2, H);
}

template <class Field>
void check_coupling(const Field& f, const Vec3<double>& x, const Mat3<double>& J) {
  // grad tr((H - H_pm) J) by central differences of the Hessian.
  const PointMass<double> pm(f.mu());
  auto tr = [&](const Vec3<double>& y) { return ((f.hessian(y) - pm.hessian(y)).cwiseProduct(J)).sum(); };
  const double h = 1e-3 * x.norm();
  Vec3<double> g_fd;
  for (int i = 0; i < 3; ++i) {
    Vec3<double> d = Vec3<double>::Zero();
    d(i) = h;
    g_fd(i) = (tr(x + d) - tr(x - d)) / (2 * h);
  }
  const Vec3<double> g = f.coupling_gradient(x, J);
  EXPECT_LT((g - g_fd).norm(), 1e-5 * g.norm()) << x.transpose();
}

Mat3<double> some_inertia() {
  Mat3<double> J;
  J << 4.97, 0.3, -0.2, 0.3, 6.16, 0.1, -0.2, 0.1, 8.37;
  return J;
}

}  // namespace

TEST(Carlson, PublishedValues) {
  // Carlson (1995), section 3 test values.
  EXPECT_NEAR(carlson_rf(1.0, 2.0, 0.0), 1.3110287771461, 1e-13);
  EXPECT_NEAR(carlson_rf(2.0, 3.0, 4.0), 0.58408284167715, 1e-13);
  EXPECT_NEAR(carlson_rd(0.0, 2.0, 1.0), 1.7972103521034, 1e-13);
  EXPECT_NEAR(carlson_rd(2.0, 3.0, 4.0), 0.16510527294261, 1e-13);
}

TEST(Carlson, IdentitiesAndPrecision) {
  for (double s : {1e-6, 0.3, 1.0, 7.0, 1e8}) {
    EXPECT_NEAR(carlson_rf(s, s, s) * std::sqrt(s), 1.0, 1e-15);
    EXPECT_NEAR(carlson_rd(s, s, s) * s * std::sqrt(s), 1.0, 1e-15);
    // Homogeneity: R_F(kx) = R_F(x)/sqrt(k), R_D(kx) = R_D(x)/k^(3/2).
    EXPECT_NEAR(carlson_rf(2 * s, 3 * s, 5 * s) * std::sqrt(s) / carlson_rf(2.0, 3.0, 5.0), 1.0, 1e-14);
    EXPECT_NEAR(carlson_rd(2 * s, 3 * s, 5 * s) * s * std::sqrt(s) / carlson_rd(2.0, 3.0, 5.0), 1.0, 1e-14);
  }
  // Legendre relation in symmetric form: R_D(x,y,z) + R_D(y,z,x) + R_D(z,x,y) = 3/sqrt(xyz).
  const double x = 79806.25 + 1e5, y = 71556.25 + 1e5, z = 64516.0 + 1e5;
  EXPECT_NEAR((carlson_rd(x, y, z) + carlson_rd(y, z, x) + carlson_rd(z, x, y)) * std::sqrt(x * y * z) / 3,
              1.0, 1e-14);
  // double against long double.
  for (auto [p, q, r] : {std::array<double, 3>{0.1, 2.0, 30.0}, std::array<double, 3>{5.0, 5.1, 5.2}}) {
    const long double rf = carlson_rf<long double>(p, q, r), rd = carlson_rd<long double>(p, q, r);
    EXPECT_NEAR(carlson_rf(p, q, r) / static_cast<double>(rf), 1.0, 4e-16);
    EXPECT_NEAR(carlson_rd(p, q, r) / static_cast<double>(rd), 1.0, 4e-16);
  }
}

TEST(Carlson, SharedDuplicationMatchesSeparateIntegrals) {
  // carlson_rf_rd3 runs one duplication sequence for R_F and the three R_D: against the separate routines
  // in long double, for spreads from nearly equal (the far field) to a factor 1e4.
  for (auto [p, q, r] :
       {std::array<double, 3>{5.2556e6, 5.2473e6, 5.2403e6}, std::array<double, 3>{1.0, 2.0, 3.0},
        std::array<double, 3>{1e-2, 1.0, 1e2}, std::array<double, 3>{7.0, 7.0, 7.0}}) {
    double rf, rd[3];
    carlson_rf_rd3(p, q, r, rf, rd);
    EXPECT_NEAR(rf / static_cast<double>(carlson_rf<long double>(p, q, r)), 1.0, 5e-16);
    EXPECT_NEAR(rd[0] / static_cast<double>(carlson_rd<long double>(q, r, p)), 1.0, 5e-16);
    EXPECT_NEAR(rd[1] / static_cast<double>(carlson_rd<long double>(p, r, q)), 1.0, 5e-16);
    EXPECT_NEAR(rd[2] / static_cast<double>(carlson_rd<long double>(p, q, r)), 1.0, 5e-16);
  }
}

TEST(PointMassField, DerivativesAndInside) {
  const PointMass<double> f(kMu);
  for (const auto& x : test_points()) check_derivatives(f, x);
  EXPECT_FALSE(f.inside(Vec3<double>(1e-3, 0, 0)));
  EXPECT_DOUBLE_EQ(f.potential(Vec3<double>(0, 0, 2)), kMu / 2);
}

TEST(Degree2Field, Derivatives) {
  const auto f = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  for (const auto& x : test_points())
    if (!f.inside(x)) {
      check_derivatives(f, x);
      check_coupling(f, x, some_inertia());
    }
}

TEST(Degree2Field, CoefficientsAndPotentialFormula) {
  const auto f = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  // docs/design.md section 9's Bennu values.
  EXPECT_NEAR(f.c20(), -0.0279809, 5e-8);
  EXPECT_NEAR(f.c22(), 0.0051688, 5e-8);
  EXPECT_EQ(f.r_ref(), kA);
  EXPECT_EQ(f.mu(), kMu);
  // The potential written as in docs/design.md section 4, term by term.
  const Vec3<double> x(400.0, -300.0, 250.0);
  const double r = x.norm(), R = f.r_ref();
  const double U = kMu / r + kMu * R * R / (r * r * r) *
                                 (f.c20() * (3 * x(2) * x(2) / (r * r) - 1) / 2 +
                                  3 * f.c22() * (x(0) * x(0) - x(1) * x(1)) / (r * r));
  EXPECT_NEAR(f.potential(x), U, 1e-15 * U);
  EXPECT_TRUE(f.inside(Vec3<double>(282.0, 0, 0)));
  EXPECT_FALSE(f.inside(Vec3<double>(283.0, 0, 0)));
}

TEST(ExactEllipsoidField, DerivativesAndCoupling) {
  const ExactEllipsoid<double> f(kMu, kA, kB, kC);
  for (const auto& x : test_points()) {
    ASSERT_FALSE(f.inside(x));
    check_derivatives(f, x);
    check_coupling(f, x, some_inertia());
  }
  // Just outside the surface (lambda ~ 0) the closed form still holds.
  const Vec3<double> s(kA * 0.6, kB * 0.6, kC * std::sqrt(1 - 0.72) * 1.001);
  ASSERT_FALSE(f.inside(s));
  check_derivatives(f, s, 1e-5);  // a step that stays outside the surface (0.07 m away)
}

TEST(ExactEllipsoidField, InsideAndLambda) {
  const ExactEllipsoid<double> f(kMu, kA, kB, kC);
  EXPECT_TRUE(f.inside(Vec3<double>(0, 0, 0)));
  EXPECT_TRUE(f.inside(Vec3<double>(282.0, 0, 0)));
  EXPECT_FALSE(f.inside(Vec3<double>(282.6, 0, 0)));
  EXPECT_TRUE(f.inside(Vec3<double>(0, 0, 253.9)));
  EXPECT_FALSE(f.inside(Vec3<double>(0, 0, 254.1)));
  // lambda solves sum x_i^2/(a_i^2 + lambda) = 1.
  for (const auto& x : test_points()) {
    const double l = f.lambda(x);
    const double s = x(0) * x(0) / (kA * kA + l) + x(1) * x(1) / (kB * kB + l) + x(2) * x(2) / (kC * kC + l);
    EXPECT_NEAR(s, 1.0, 1e-15);
  }
}

TEST(ExactEllipsoidField, SphereIsPointMass) {
  // A homogeneous sphere attracts like a point mass outside it.
  const ExactEllipsoid<double> f(kMu, 300.0, 300.0, 300.0);
  const PointMass<double> p(kMu);
  for (const auto& x : test_points()) {
    if (f.inside(x)) continue;
    EXPECT_NEAR(f.potential(x), p.potential(x), 1e-14 * p.potential(x));
    EXPECT_LT((f.acceleration(x) - p.acceleration(x)).norm(), 1e-14 * p.acceleration(x).norm());
    EXPECT_LT((f.hessian(x) - p.hessian(x)).norm(), 1e-13 * p.hessian(x).norm());
  }
}

TEST(ExactEllipsoidField, FarFieldLimits) {
  const ExactEllipsoid<double> f(kMu, kA, kB, kC);
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const Vec3<double> u = Vec3<double>(0.3, -0.5, 0.8).normalized();
  // U -> mu/r: the relative departure is the degree-2 term, O((a/r)^2).
  for (double r : {1e4, 1e5, 1e6, 1e7}) {
    const double rel = std::abs(f.potential(r * u) * r / kMu - 1);
    EXPECT_LT(rel, 0.05 * (kA / r) * (kA / r)) << r;
  }
  // and the departure itself is the degree-2 term, to O((a/r)^2) relative.
  for (double r : {1e4, 1e5}) {
    const double nc_exact = f.potential(r * u) - kMu / r;
    const double nc_d2 = d2.potential(r * u) - kMu / r;
    EXPECT_LT(std::abs(nc_exact / nc_d2 - 1), 2 * (kA / r) * (kA / r)) << r;
  }
}

namespace {
// Gauss-Legendre nodes and weights on [-1, 1] by Newton on P_n.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}
}  // namespace

TEST(ExactEllipsoidField, AgainstVolumeIntegral) {
  // U(x) = G rho int dV/|x - y| and a = G rho int (y - x)/|x - y|^3 dV over the ellipsoid, y = diag(a,b,c) s,
  // s in the unit ball, by a Gauss-Legendre product rule in (radius, cos(polar), azimuth): the integrand is
  // smooth for exterior points, so a modest rule converges to round-off (measured 1e-14).
  const ExactEllipsoid<double> f(kMu, kA, kB, kC);
  const int nr = 24, nt = 32, np = 64;
  std::vector<double> xr, wr, xt, wt;
  gauss_legendre(nr, xr, wr);
  gauss_legendre(nt, xt, wt);
  const double Grho = kMu / (4.0 / 3.0 * M_PI * kA * kB * kC);
  for (const Vec3<double>& x : {Vec3<double>(450, 0, 0), Vec3<double>(300, -250, 200),
                                Vec3<double>(0, 0, 420), Vec3<double>(-800, 300, 100)}) {
    double U = 0;
    Vec3<double> a = Vec3<double>::Zero();
    for (int i = 0; i < nr; ++i) {
      const double s = (xr[i] + 1) / 2, ws = wr[i] / 2 * s * s;
      for (int j = 0; j < nt; ++j) {
        const double ct = xt[j], st = std::sqrt(1 - ct * ct);
        for (int k = 0; k < np; ++k) {
          const double ph = 2 * M_PI * (k + 0.5) / np;  // periodic: the midpoint rule is spectral
          const Vec3<double> y(kA * s * st * std::cos(ph), kB * s * st * std::sin(ph), kC * s * ct);
          const Vec3<double> d = y - x;
          const double dn = d.norm();
          const double wgt = ws * wt[j] * (2 * M_PI / np) * kA * kB * kC;
          U += wgt / dn;
          a += (wgt / (dn * dn * dn)) * d;
        }
      }
    }
    U *= Grho;
    a *= Grho;
    std::printf("volume integral at [%g %g %g]: U rel diff %.2e, a rel diff %.2e\n", x(0), x(1), x(2),
                f.potential(x) / U - 1, (f.acceleration(x) - a).norm() / a.norm());
    EXPECT_NEAR(f.potential(x) / U, 1.0, 1e-12) << x.transpose();
    EXPECT_LT((f.acceleration(x) - a).norm(), 1e-12 * a.norm()) << x.transpose();
  }
}

TEST(Degree2VsExact, FallsAsInverseFourthPower) {
  // The degree-2 field of the ellipsoid differs from the exact one by the degree-4 term: the relative
  // acceleration difference falls as r^-4 and is <= 1e-4 at 1 km for Bennu.
  const ExactEllipsoid<double> f(kMu, kA, kB, kC);
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  for (const Vec3<double>& u0 : {Vec3<double>(1, 0, 0), Vec3<double>(0, 0, 1), Vec3<double>(0.6, -0.5, 0.4),
                                 Vec3<double>(-0.2, 0.9, 0.3)}) {
    const Vec3<double> u = u0.normalized();
    auto rel = [&](double r) {
      const Vec3<double> x = r * u;
      return (d2.acceleration(x) - f.acceleration(x)).norm() / f.acceleration(x).norm();
    };
    std::printf("degree-2 vs exact, direction [%.2f %.2f %.2f]: rel %.2e at 1 km, slope 1-2 km %.3f\n", u(0),
                u(1), u(2), rel(1000.0), std::log(rel(2000.0) / rel(1000.0)) / std::log(2.0));
    EXPECT_LE(rel(1000.0), 1e-4) << u.transpose();
    for (double r : {1000.0, 2000.0, 4000.0}) {
      const double slope = std::log(rel(2 * r) / rel(r)) / std::log(2.0);
      EXPECT_NEAR(slope, -4.0, 0.15) << r << " " << u.transpose();
    }
  }
}

TEST(ModelVariant, DispatchesToTheField) {
  const auto d2 = Degree2<double>::from_ellipsoid(kMu, kA, kB, kC);
  const ExactEllipsoid<double> ee(kMu, kA, kB, kC);
  const Model<double> m2(d2), me(ee), mp{PointMass<double>(kMu)};
  const Vec3<double> x(400.0, -300.0, 250.0);
  EXPECT_EQ(m2.potential(x), d2.potential(x));
  EXPECT_EQ(me.acceleration(x), ee.acceleration(x));
  EXPECT_EQ(me.hessian(x), ee.hessian(x));
  EXPECT_EQ(mp.mu(), kMu);
  EXPECT_EQ(me.coupling_gradient(x, some_inertia()), ee.coupling_gradient(x, some_inertia()));
  EXPECT_TRUE(m2.inside(Vec3<double>(100, 0, 0)));
  EXPECT_TRUE(me.inside(Vec3<double>(100, 0, 0)));
  EXPECT_FALSE(mp.inside(Vec3<double>(100, 0, 0)));
  EXPECT_NE(me.get_if<ExactEllipsoid<double>>(), nullptr);
  EXPECT_TRUE(m2.valid() && me.valid() && mp.valid());
  EXPECT_FALSE(Model<double>(PointMass<double>(-1.0)).valid());
  EXPECT_FALSE(Model<double>(ExactEllipsoid<double>(1.0, 1.0, 0.0, 1.0)).valid());
}
