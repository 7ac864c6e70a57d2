// The embedded build: this translation unit is compiled with -fno-exceptions -fno-rtti (CMakeLists.txt) and
// -Wall -Wextra -Wpedantic -Werror. It includes every public header and instantiates the closed loop with
// each filter (UKF, EKF, invariant EKF on filter::Tse3Model), the controller and each gravity field, and
// checks that they work there: the loops complete with a consistent filter, the fields agree with
// independent references, and the parsers' error-code path reports bad input without an exception.
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(__GXX_RTTI) || defined(__cpp_rtti)
#error "test_no_exceptions.cpp must be compiled with -fno-exceptions -fno-rtti"
#endif

#include <gtest/gtest.h>

#include <cmath>

#include "bennu_fixture.hpp"
#include "tse3gnc/control/morse.hpp"
#include "tse3gnc/control/tracking.hpp"
#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/gravity/carlson.hpp"
#include "tse3gnc/dynamics/gravity/degree2.hpp"
#include "tse3gnc/dynamics/gravity/exact_ellipsoid.hpp"
#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"
#include "tse3gnc/dynamics/gravity/point_mass.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"
#include "tse3gnc/dynamics/gravity/sh_file.hpp"
#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"
#include "tse3gnc/dynamics/lgvi.hpp"
#include "tse3gnc/dynamics/propagate.hpp"
#include "tse3gnc/dynamics/rigid_body.hpp"
#include "tse3gnc/dynamics/rkmk4.hpp"
#include "tse3gnc/dynamics/srp.hpp"
#include "tse3gnc/dynamics/state.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/consistency.hpp"
#include "tse3gnc/filter/covariance.hpp"
#include "tse3gnc/filter/ekf.hpp"
#include "tse3gnc/filter/filter_core.hpp"
#include "tse3gnc/filter/iekf.hpp"
#include "tse3gnc/filter/measurement.hpp"
#include "tse3gnc/filter/model_contract.hpp"
#include "tse3gnc/filter/model_measurement.hpp"
#include "tse3gnc/filter/options.hpp"
#include "tse3gnc/filter/tse3_jacobians.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/filter/ukf.hpp"
#include "tse3gnc/filter/update_result.hpp"
#include "tse3gnc/geometry/ray_triangle.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/guidance/attitude.hpp"
#include "tse3gnc/guidance/hover.hpp"
#include "tse3gnc/guidance/orbit.hpp"
#include "tse3gnc/guidance/reference.hpp"
#include "tse3gnc/invalid_argument.hpp"
#include "tse3gnc/io/text.hpp"
#include "tse3gnc/lie/se3.hpp"
#include "tse3gnc/lie/series.hpp"
#include "tse3gnc/lie/so3.hpp"
#include "tse3gnc/sensors/altimeter.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/check.hpp"
#include "tse3gnc/sensors/gyro.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"
#include "tse3gnc/sensors/star_tracker.hpp"
#include "tse3gnc/sim/closed_loop.hpp"
#include "tse3gnc/sim/domain.hpp"
#include "tse3gnc/sim/flight_loop.hpp"
#include "tse3gnc/sim/random.hpp"
#include "tse3gnc/status.hpp"

static_assert(!TSE3GNC_HAS_EXCEPTIONS, "invalid_argument.hpp must see the no-exceptions build");

namespace {

using namespace tse3gnc;
using Field = gravity::Model<double>;

/// Mean NEES after the first 20 s, and the final position error of the estimate.
template <class Loop>
void run_and_check(Loop& l, const char* name) {
  l.advance(l.steps_total());
  ASSERT_EQ(l.termination(), sim::Termination::completed) << name;
  const auto& r = l.record();
  double nees = 0;
  int n = 0;
  for (int i = 0; i < l.samples(); ++i)
    if (r.t[i] >= 20 && std::isfinite(r.nees[i])) {
      nees += r.nees[i];
      ++n;
    }
  ASSERT_GT(n, 0) << name;
  nees /= n;
  // 12 degrees of freedom: a consistent filter's mean NEES is near 12 (wide band: ~200 correlated samples).
  EXPECT_GT(nees, 4.0) << name;
  EXPECT_LT(nees, 30.0) << name;
  // The final error in the filter's coordinates lies within 4 of its own sigmas, component by component.
  const int k = l.samples() - 1;
  for (int a = 0; a < 12; ++a)
    EXPECT_LT(std::abs(r.err[12 * k + a]), 4 * r.sigma[12 * k + a]) << name << " " << a;
  EXPECT_LT(r.sigma[12 * k + 3], 100.0) << name;  // better than one 100 m measurement
}

TEST(NoExceptions, ClosedLoopWithEachFilter) {
  const Field d2 = gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5);
  sim::ClosedLoop<Field, filter::Ukf> ukf(tse3gnc_test::bennu_hover(40.0, d2));
  sim::ClosedLoop<Field, filter::Ekf> ekf(tse3gnc_test::bennu_hover(40.0, d2));
  sim::ClosedLoop<Field, filter::Iekf> iekf(tse3gnc_test::bennu_hover(40.0, d2));
  run_and_check(ukf, "ukf");
  run_and_check(ekf, "ekf");
  run_and_check(iekf, "iekf");
  // A plain (non-variant) field type instantiates the loop too.
  sim::ClosedLoop<gravity::Degree2<double>> plain(
      tse3gnc_test::bennu_hover(40.0, gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5)));
  run_and_check(plain, "degree2");
  EXPECT_EQ(plain.record().est_state, ukf.record().est_state);  // the variant's dispatch changes nothing
}

TEST(NoExceptions, EachGravityFieldAgreesWithAReference) {
  const double mu = 5.2, a = 282.5, b = 267.5, c = 254.0;
  const Vec3<double> x(900, -700, 400);
  // Spherical harmonics built from Degree2's coefficients (unnormalized) reproduce Degree2.
  const gravity::Degree2<double> d2(mu, -0.0279809, 0.0051688, a);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, 3), S = Eigen::MatrixXd::Zero(3, 3);
  C(0, 0) = 1;
  C(2, 0) = -0.0279809;
  C(2, 2) = 0.0051688;
  const gravity::SphericalHarmonics<double> sh(mu, a, C, S, false);
  EXPECT_LT(std::abs(sh.potential(x) / d2.potential(x) - 1), 1e-13);
  // The polyhedron of a fine ellipsoid mesh approaches the exact ellipsoid (second order in the edge).
  const gravity::TriMesh m = gravity::ellipsoid_mesh(a, b, c, 3);
  ASSERT_EQ(gravity::mesh_error(m.vertices, m.faces), "");
  const auto poly = gravity::Polyhedron<double>::from_mu(m, mu);
  const gravity::ExactEllipsoid<double> ell(mu, a, b, c);
  EXPECT_LT(std::abs(poly.potential(x) / ell.potential(x) - 1), 2e-3);
  // Far away (30 radii) every field is the point mass, up to its degree-2 term (~(a/r)^2 C20 = 3e-5) and,
  // for the polyhedron, the cancellation among its face and edge sums.
  const gravity::PointMass<double> pm(mu);
  const Vec3<double> far(6e3, -5e3, 4e3);
  int k = 0;
  for (const Field& f : {Field(pm), Field(d2), Field(ell), Field(sh), Field(poly)})
    EXPECT_LT(std::abs(f.potential(far) / pm.potential(far) - 1), 1e-4) << "field " << k++;
}

TEST(NoExceptions, ControllerAndParsersErrorPath) {
  control::TrackingController<double> ctl(RigidBody<double>{}, control::TrackingGains<double>{});
  State<double> xs;
  Reference<double> ref;
  ref.r = Vec3<double>(1, 0, 0);
  const Vec6<double> u = ctl.wrench(xs, ref);
  EXPECT_TRUE(u.allFinite());
  EXPECT_GT(u.tail<3>().dot(ref.r), 0);  // pushes towards the reference
  const gravity::MeshResult bad = gravity::parse_obj_text("v 0 0 nan\n", "x.obj");
  EXPECT_FALSE(bad);
  EXPECT_NE(bad.error.find("line 1"), std::string::npos);
  const gravity::ShResult sbad = gravity::parse_sh_text("r_ref 1\nmu 1\nnormalized 1\n2 0 0.1\n", "x.txt");
  EXPECT_NE(sbad.error.find("line 4"), std::string::npos);
}

}  // namespace
