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
  for (const auto* v : {&r.true_state, &r.est_state, &r.u, &r.nees, &r.nis})
    std::fwrite(v->data(), sizeof(double), v->size(), f);
  std::fclose(f);
  std::printf("%d samples written to %s\n", l.samples(), argv[1]);
  return 0;
}
