// `make cross` (issue 17): runs the Bennu hover closed loop (60 s, UKF, degree-2 field) and writes its record
// (true and estimated states, wrench, NEES, NIS) as raw doubles to argv[1], so that the x86-64 and ARM builds
// can be compared bit for bit (tests/cross/compare.py).
#include <cstdio>

#include "../cpp/bennu_fixture.hpp"
#include "tse3gnc/dynamics/gravity/model.hpp"

int main(int argc, char** argv) {
  using namespace tse3gnc;
  using Field = gravity::Model<double>;
  if (argc < 2) return 2;
  sim::ClosedLoop<Field> l(
      tse3gnc_test::bennu_hover(60.0, Field(gravity::Degree2<double>(5.2, -0.0279809, 0.0051688, 282.5))));
  l.advance(l.steps_total());
  if (l.termination() != sim::Termination::completed) return 1;
  const auto& r = l.record();
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) return 1;
  // per sample: the true and the estimated state (R row-major, r, omega, v), the wrench, NEES and NIS
  auto put = [f](const double* p, size_t n) { std::fwrite(p, sizeof(double), n, f); };
  for (const auto* states : {&r.truth, &r.estimate})
    for (const auto& x : *states) {
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R = x.R;
      put(R.data(), 9);
      put(x.r.data(), 3);
      put(x.omega.data(), 3);
      put(x.v.data(), 3);
    }
  for (const auto& u : r.u) put(u.data(), 6);
  put(r.nees.data(), r.nees.size());
  put(r.nis.data(), r.nis.size());
  std::fclose(f);
  std::printf("%d samples written to %s\n", l.samples(), argv[1]);
  return 0;
}
