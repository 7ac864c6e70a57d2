// Shared helpers of the sensor tests: the Bennu meshes in scenarios/data/ (found from this file's path, or
// TSE3GNC_DATA_DIR), the TSE(3) retraction for finite differences, and a brute-force ray cast over every
// face.
#pragma once

#include <cstdlib>
#include <limits>
#include <string>

#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/filter/tse3_model.hpp"
#include "tse3gnc/geometry/ray_triangle.hpp"
#include "tse3gnc/geometry/shape.hpp"

namespace tse3gnc_test {

inline std::string data_dir() {
  if (const char* e = std::getenv("TSE3GNC_DATA_DIR")) return e;
  std::string here = __FILE__;  // .../tests/cpp/sensors_fixture.hpp
  here = here.substr(0, here.find_last_of('/'));
  here = here.substr(0, here.find_last_of('/'));
  return here.substr(0, here.find_last_of('/')) + "/scenarios/data";
}

inline const tse3gnc::geometry::Shape<double>& bennu5000() {
  static const tse3gnc::geometry::Shape<double> s =
      tse3gnc::geometry::Shape<double>::from_file(data_dir() + "/bennu_v20_spc_5000f.obj");
  return s;
}

/// The nearest hit of o + t d over every face of the mesh, t in [t_min, t_max]: (t, face), t < 0 if none.
inline std::pair<double, int> brute_first_hit(const tse3gnc::gravity::TriMesh& m, const Eigen::Vector3d& o,
                                              const Eigen::Vector3d& d, double t_min, double t_max) {
  double best = t_max;
  int face = -1;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Eigen::Vector3d a = m.vertices[m.faces[f][0]], b = m.vertices[m.faces[f][1]],
                          c = m.vertices[m.faces[f][2]];
    const double t = tse3gnc::geometry::ray_triangle<double>(o, d, a, b - a, c - a, t_min, best);
    if (t >= 0) best = t, face = static_cast<int>(f);
  }
  return {face >= 0 ? best : -1.0, face};
}

}  // namespace tse3gnc_test
