// Polyhedron gravity (Werner & Scheeres): a cube against the closed-form prism potential, an ellipsoid mesh
// converging to ExactEllipsoid at second order in the edge length, finite-difference derivatives, the
// Laplacian inside/outside, the far field, mesh checks and OBJ/PLY reading.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"

using namespace tse3gnc;
using namespace tse3gnc::gravity;
using Poly = Polyhedron<double>;
using V3 = Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Cube [-h, h]^3 from quads (CCW seen from outside), split into triangles.
TriMesh cube_mesh(double h) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 4 ? h : -h, i & 2 ? h : -h, i & 1 ? h : -h);
  const int q[6][4] = {{4, 6, 7, 5}, {0, 1, 3, 2}, {2, 3, 7, 6}, {0, 4, 5, 1}, {1, 5, 7, 3}, {0, 2, 6, 4}};
  for (const auto& f : q) {
    m.faces.push_back({f[0], f[1], f[2]});
    m.faces.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// Closed-form potential of a homogeneous rectangular prism (MacMillan 1930; Nagy 1966):
// U = G rho [[[ xy ln(z+r) + yz ln(x+r) + zx ln(y+r) - x^2/2 atan(yz/(xr)) - y^2/2 atan(zx/(yr))
//              - z^2/2 atan(xy/(zr)) ]]] over the corner offsets from the field point.
double prism_potential(double G_rho, double h, const V3& p) {
  double U = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const double x = (i ? h : -h) - p.x(), y = (j ? h : -h) - p.y(), z = (k ? h : -h) - p.z();
        const double r = std::sqrt(x * x + y * y + z * z);
        const double f = x * y * std::log(z + r) + y * z * std::log(x + r) + z * x * std::log(y + r) -
                         x * x / 2 * std::atan(y * z / (x * r)) - y * y / 2 * std::atan(z * x / (y * r)) -
                         z * z / 2 * std::atan(x * y / (z * r));
        U += ((i + j + k) % 2 == 1 ? 1.0 : -1.0) * f;  // + at the all-upper corner
      }
  return G_rho * U;
}

double mean_edge(const TriMesh& m) {
  double s = 0;
  for (const auto& t : m.faces)
    for (int k = 0; k < 3; ++k) s += (m.vertices[t[k]] - m.vertices[t[(k + 1) % 3]]).norm();
  return s / (3.0 * m.faces.size());
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

TEST(Polyhedron, CubeMatchesClosedForm) {
  const double h = 100, rho = 2000;
  const Poly p = Poly::from_density(cube_mesh(h), rho);
  EXPECT_NEAR(p.volume(), 8 * h * h * h, 1e-6);
  EXPECT_NEAR(p.mu(), Poly::G_SI * rho * 8 * h * h * h, 1e-15);
  double worst = 0;
  for (const V3& x : {V3(130, 41, 23), V3(-250, 170, 90), V3(37, -22, 310), V3(1000, 2000, -1500),  // outside
                      V3(31, -47, 12), V3(-93, 88, 71)}) {                                          // inside
    const double ref = prism_potential(p.G_rho(), h, x);
    const double e = std::abs(p.potential(x) - ref) / std::abs(ref);
    worst = std::max(worst, e);
    // Both forms cancel terms ~ (r/U)^2 larger than U far away: 1e-11 at 27 h, round-off near the cube.
    EXPECT_LT(e, x.norm() > 1000 ? 1e-11 : 1e-13) << x.transpose();
  }
  std::printf("FIGURE polyhedron_cube max_rel_U_vs_closed_form %.3g\n", worst);
}

TEST(Polyhedron, DerivativesLaplacianAndInside) {
  const Poly p = Poly::from_density(cube_mesh(100), 2000);
  const double fourpiGrho = 4 * kPi * p.G_rho();
  for (const V3& x : {V3(130, 41, 23), V3(-250, 170, 90), V3(31, -47, 12), V3(-93, 88, 71), V3(0, 0, 0)}) {
    const bool in = x.cwiseAbs().maxCoeff() < 100;
    EXPECT_EQ(p.inside(x), in);
    const double h = 1e-2;
    V3 ga;
    Mat3<double> gh;
    for (int i = 0; i < 3; ++i) {
      V3 e = V3::Zero();
      e(i) = h;
      ga(i) = (-p.potential(x + 2 * e) + 8 * p.potential(x + e) - 8 * p.potential(x - e) +
               p.potential(x - 2 * e)) /
              (12 * h);
      gh.col(i) = (-p.acceleration(x + 2 * e) + 8 * p.acceleration(x + e) - 8 * p.acceleration(x - e) +
                   p.acceleration(x - 2 * e)) /
                  (12 * h);
    }
    const V3 a = p.acceleration(x);
    const Mat3<double> H = p.hessian(x);
    const double as = std::max(a.norm(), fourpiGrho * 100);  // acceleration scale (a = 0 at the centre)
    EXPECT_LT((a - ga).norm(), 1e-8 * as) << x.transpose();
    EXPECT_LT((H - gh).norm(), 1e-7 * fourpiGrho) << x.transpose();
    EXPECT_LT((H - H.transpose()).norm(), 1e-14 * fourpiGrho);
    // Poisson: tr H = 0 outside, -4 pi G rho inside; the Laplacian from the solid angles agrees.
    EXPECT_NEAR(H.trace(), in ? -fourpiGrho : 0.0, 1e-12 * fourpiGrho) << x.transpose();
    EXPECT_NEAR(p.laplacian(x), in ? -fourpiGrho : 0.0, 1e-12 * fourpiGrho);
  }
  // Symmetry: zero acceleration at the cube's centre.
  EXPECT_LT(p.acceleration(V3::Zero()).norm(), 1e-13 * fourpiGrho * 100);
}

TEST(Polyhedron, FarFieldTendsToPointMass) {
  const TriMesh m = ellipsoid_mesh(282.5, 267.5, 254.0, 2);
  const Poly p = Poly::from_mu(m, 5.2);
  EXPECT_NEAR(p.mu(), 5.2, 1e-14);
  const V3 dir = V3(0.3, -0.7, 0.5).normalized();
  double prev = 1;
  for (double r : {1e3, 1e4, 1e5}) {
    const V3 x = r * dir;
    const double e = std::abs(p.potential(x) * r / 5.2 - 1);
    const double ea = (p.acceleration(x) + 5.2 * x / (r * r * r)).norm() / (5.2 / (r * r));
    std::printf("FIGURE polyhedron_far_field r %.0e rel_U %.3g rel_a %.3g\n", r, e, ea);
    EXPECT_LT(e, prev);  // the C20-like term falls as (R/r)^2
    EXPECT_LT(ea, 5 * 282.5 * 282.5 / (r * r));
    prev = e;
  }
  EXPECT_LT(prev, 1e-7);
}

TEST(Polyhedron, EllipsoidMeshConvergesAtSecondOrder) {
  const double a = 282.5, b = 267.5, c = 254.0, mu = 5.2;
  const ExactEllipsoid<double> ex(mu, a, b, c);
  const std::vector<V3> pts = {V3(1.2 * a, 0.1 * a, 0.05 * a), V3(-0.3 * a, 0.8 * a, -1.0 * a),
                               V3(0.5 * a, 0.6 * a, 0.6 * a) * 1.3};
  std::vector<double> hs, eu, ea;
  for (int level = 1; level <= 4; ++level) {
    const TriMesh m = ellipsoid_mesh(a, b, c, level);
    const Poly p = Poly::from_mu(m, mu);  // same mu: only the shape error remains
    double wu = 0, wa = 0;
    for (const V3& x : pts) {
      wu = std::max(wu, std::abs(p.potential(x) - ex.potential(x)) / ex.potential(x));
      wa = std::max(wa, (p.acceleration(x) - ex.acceleration(x)).norm() / ex.acceleration(x).norm());
    }
    hs.push_back(mean_edge(m));
    eu.push_back(wu);
    ea.push_back(wa);
    std::printf("FIGURE polyhedron_ellipsoid faces %zu edge %.2f m rel_U %.3g rel_a %.3g\n", m.faces.size(),
                hs.back(), wu, wa);
  }
  const double su = slope(hs, eu), sa = slope(hs, ea);
  std::printf("FIGURE polyhedron_ellipsoid order U %.3f a %.3f\n", su, sa);
  EXPECT_NEAR(su, 2.0, 0.25);
  EXPECT_NEAR(sa, 2.0, 0.25);
}

TEST(Polyhedron, MeshChecks) {
  auto msg = [](const TriMesh& m) {
    try {
      Poly::from_mu(m, 1.0);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TriMesh m = cube_mesh(1);
  EXPECT_EQ(msg(m), "no error");
  TriMesh open = m;
  open.faces.pop_back();
  EXPECT_NE(msg(open).find("not closed"), std::string::npos) << msg(open);
  TriMesh flip = m;
  std::swap(flip.faces[3][1], flip.faces[3][2]);
  EXPECT_NE(msg(flip).find("orientation"), std::string::npos) << msg(flip);
  TriMesh inward = m;
  for (auto& f : inward.faces) std::swap(f[1], f[2]);
  EXPECT_NE(msg(inward).find("inward"), std::string::npos) << msg(inward);
  TriMesh bad = m;
  bad.faces[0][2] = 8;
  EXPECT_NE(msg(bad).find("outside [0, 7]"), std::string::npos) << msg(bad);
  TriMesh rep = m;
  rep.faces[0][2] = rep.faces[0][1];
  EXPECT_NE(msg(rep).find("repeats"), std::string::npos) << msg(rep);
  TriMesh tet;
  tet.vertices = {V3(0, 0, 0), V3(1, 0, 0), V3(0, 1, 0), V3(0.5, 0, 0)};  // v3 on the edge v0-v1
  tet.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NE(msg(tet).find("zero area"), std::string::npos) << msg(tet);
  EXPECT_THROW(Poly::from_mu(m, -1.0), std::invalid_argument);
  EXPECT_THROW(Poly::from_density(m, 0.0), std::invalid_argument);
}

TEST(Polyhedron, ReadsObjAndPly) {
  const TriMesh m = ellipsoid_mesh(3, 2, 1, 1);
  const std::string obj = ::testing::TempDir() + "/poly_test.obj",
                    ply = ::testing::TempDir() + "/poly_test.ply";
  {
    std::ofstream f(obj);
    f.precision(17);
    f << "# test\no body\n";
    for (const auto& v : m.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    f << "vn 0 0 1\n";
    for (const auto& t : m.faces)
      f << "f " << t[0] + 1 << "//1 " << t[1] + 1 << "//1 " << t[2] + 1 << "//1\n";
  }
  {
    std::ofstream f(ply);
    f.precision(17);
    f << "ply\nformat ascii 1.0\ncomment test\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty float confidence\nelement face "
      << m.faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& v : m.vertices) f << v.x() << " " << v.y() << " " << v.z() << " 1\n";
    for (const auto& t : m.faces) f << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  }
  const V3 x(4, 1, -2);
  const Poly p0 = Poly::from_mu(m, 1.0), p1 = Poly::from_mu(read_mesh(obj), 1.0),
             p2 = Poly::from_mu(read_mesh(ply), 1.0);
  EXPECT_DOUBLE_EQ(p1.potential(x), p0.potential(x));
  EXPECT_DOUBLE_EQ(p2.potential(x), p0.potential(x));
  // Quads are split into triangles; a cube written with quads gives the cube.
  {
    std::ofstream f(obj);
    const TriMesh c = cube_mesh(1);
    for (const auto& v : c.vertices) f << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
    f << "f 5 7 8 6\nf 1 2 4 3\nf 3 4 8 7\nf 1 5 6 2\nf 2 6 8 4\nf 1 3 7 5\n";
  }
  EXPECT_NEAR(Poly::from_mu(read_mesh(obj), 1.0).volume(), 8.0, 1e-14);
  EXPECT_THROW(read_mesh(obj + ".stl"), std::invalid_argument);
  EXPECT_THROW(read_mesh(::testing::TempDir() + "/missing.obj"), std::invalid_argument);
  EXPECT_NEAR(load_polyhedron(ply, 2.5).mu(), 2.5, 1e-15);
}

TEST(Polyhedron, Atan2ArrayIsAccurate) {
  using A = Eigen::Array<double, 16, 1>;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst = 0;
  for (int it = 0; it < 2000; ++it) {
    A y, x;
    for (int k = 0; k < 16; ++k) {
      const double m = g(rng), e = g(rng);  // in this order (the operands of * are unsequenced)
      y(k) = m * std::pow(10.0, 3 * e);
      x(k) = g(rng);
    }
    if (it == 0) x(0) = 0, y(1) = 0.0, y(1) = 1e-300, x(2) = -1, y(2) = 1e-20, x(3) = 0, y(3) = -2;
    const A r = gravity::detail::atan2_array(y, x);
    for (int k = 0; k < 16; ++k) {
      const double ref = std::atan2(y(k), x(k));
      worst = std::max(worst, std::abs(r(k) - ref) / std::max(std::abs(ref), 1e-300));
    }
  }
  std::printf("FIGURE atan2_array max_rel_err %.3g\n", worst);
  EXPECT_LT(worst, 4e-16);  // 2 ulp
}

TEST(Polyhedron, InsideTheGravityModelVariant) {
  const Poly p = Poly::from_mu(ellipsoid_mesh(282.5, 267.5, 254.0, 2), 5.2);
  const Model<double> m(p);  // shares the mesh tables: no copy of the arrays
  const V3 x(400, -100, 250);
  EXPECT_EQ(m.potential(x), p.potential(x));
  EXPECT_EQ(m.hessian(x), p.hessian(x));
  EXPECT_EQ(m.mu(), p.mu());
  EXPECT_TRUE(m.inside(V3(10, 20, 30)));
  EXPECT_FALSE(m.inside(x));
}

TEST(Polyhedron, CouplingGradientMatchesFiniteDifferences) {
  // grad_x tr((H - H_pm) J): the third-derivative term of the wrench (field.hpp), by central differences.
  const Poly p = Poly::from_mu(ellipsoid_mesh(282.5, 267.5, 254.0, 2), 5.2);
  Mat3<double> J;
  J << 4.97, 0.3, -0.2, 0.3, 6.16, 0.1, -0.2, 0.1, 8.37;
  auto f = [&](const V3& x) {
    Mat3<double> Hpm;
    detail::point_mass_terms(p.mu(), x, static_cast<double*>(nullptr), static_cast<V3*>(nullptr), &Hpm);
    return ((p.hessian(x) - Hpm) * J).trace();
  };
  for (const V3& x : {V3(400, -100, 250), V3(-300, 200, -150), V3(0, 0, 320), V3(150, 50, 40)}) {
    const double h = 1e-2;
    V3 g;
    for (int i = 0; i < 3; ++i) {
      V3 e = V3::Zero();
      e(i) = h;
      g(i) = (-f(x + 2 * e) + 8 * f(x + e) - 8 * f(x - e) + f(x - 2 * e)) / (12 * h);
    }
    const V3 c = p.coupling_gradient(x, J);
    EXPECT_LT((c - g).norm(), 1e-6 * g.norm() + 1e-18)
        << x.transpose() << " | " << c.transpose() << " | " << g.transpose();
  }
}

TEST(Polyhedron, WrenchTermsEqualTheSeparateFunctions) {
  // The fused pass (one edge loop, one face loop) against evaluate, coupling_gradient and inside: the same
  // terms in the same order per accumulator, so equal to the bit where the compiler does not contract
  // multiply-adds (the test build); within round-off where it does. Outside, inside, and through the
  // gravity::Model variant and the wrench (dynamics/wrench.hpp) likewise.
  const Poly p = Poly::from_mu(ellipsoid_mesh(282.5, 267.5, 254.0, 2), 5.2);
  const Model<double> mv(p);
  Mat3<double> J;
  J << 4.97, 0.3, -0.2, 0.3, 6.16, 0.1, -0.2, 0.1, 8.37;
#ifdef __FP_FAST_FMA
  const double tol = 1e-13;
#else
  const double tol = 0.0;
#endif
  for (const V3& x :
       {V3(400, -100, 250), V3(-300, 200, -150), V3(0, 0, 320), V3(150, 50, 40), V3(1e4, 2e3, -5e3)}) {
    V3 a, cg, a2, cg2;
    Mat3<double> H, H2;
    const bool in = p.wrench_terms(x, J, a, H, cg);
    const bool in2 = mv.wrench_terms(x, J, a2, H2, cg2);
    EXPECT_EQ(in, p.inside(x)) << x.transpose();
    EXPECT_EQ(in2, in);
    const V3 ae = p.acceleration(x), ce = p.coupling_gradient(x, J);
    const Mat3<double> He = p.hessian(x);
    EXPECT_LE((a - ae).norm(), tol * ae.norm()) << x.transpose();
    EXPECT_LE((H - He).norm(), tol * He.norm()) << x.transpose();
    EXPECT_LE((cg - ce).norm(), tol * ce.norm()) << x.transpose();
    EXPECT_EQ(a2, a);
    EXPECT_EQ(H2, H);
    EXPECT_EQ(cg2, cg);
  }
}
