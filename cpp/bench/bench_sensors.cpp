// Benchmarks of the sensor models on the Bennu v20 shape (5000 and 12288 faces, and a 196,608-face
// subdivision of the latter generated here): BVH build, camera visibility + projection for 500 landmarks
// (one image), one altimeter ray. Thread CPU time per call, median of batches (robust on a shared machine).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "bench.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/sensors/altimeter.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"

using namespace tse3gnc;

namespace {

double thread_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

template <class F>
double cpu_ns_per_call(F&& f, long iters, int batches = 7) {
  std::vector<double> ns;
  for (long i = 0; i < iters / 10 + 1; ++i) f();
  for (int b = 0; b < batches; ++b) {
    const double t0 = thread_ns();
    for (long i = 0; i < iters; ++i) f();
    ns.push_back((thread_ns() - t0) / static_cast<double>(iters));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

std::string data_dir() {
  std::string here = __FILE__;  // .../cpp/bench/bench_sensors.cpp
  for (int k = 0; k < 3; ++k) here = here.substr(0, here.find_last_of('/'));
  return here + "/scenarios/data";
}

// Midpoint subdivision (each face into 4, shared edges split once: the mesh stays closed).
gravity::TriMesh subdivide(const gravity::TriMesh& m) {
  gravity::TriMesh out{m.vertices, {}};
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int i, int j) {
    const auto key = std::make_pair(std::min(i, j), std::max(i, j));
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    out.vertices.push_back(0.5 * (m.vertices[static_cast<size_t>(i)] + m.vertices[static_cast<size_t>(j)]));
    return mid[key] = static_cast<int>(out.vertices.size()) - 1;
  };
  out.faces.reserve(4 * m.faces.size());
  for (const auto& t : m.faces) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.faces.push_back({t[0], ab, ca});
    out.faces.push_back({t[1], bc, ab});
    out.faces.push_back({t[2], ca, bc});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

void run(const char* tag, const gravity::TriMesh& mesh) {
  const double t0 = thread_ns();
  const geometry::Shape<double> shape(mesh);
  const double build_ms = (thread_ns() - t0) * 1e-6;
  std::printf("# %s: %d faces, %d BVH nodes, depth %d\n", tag, shape.face_count(), shape.node_count(),
              shape.depth());
  bench::report((std::string("shape_build_") + tag).c_str(), build_ms, "ms");
  const auto map = sensors::LandmarkMap<double>::generate(shape, 500, 1);

  // Hover 1 km above the surface (1.25 km from the centre), camera boresight (S z) at the centre, the Sun
  // 30 deg from the spacecraft direction (phase angle 30 deg).
  sensors::Camera<double> cam;  // 1024 x 1024 px, 20 deg field of view, 70/80 deg emission/incidence
  const Vec3<double> r(1000.0, 500.0, 550.0);
  State<double> x;
  x.r = r * (1250.0 / r.norm());
  x.R = Eigen::Quaterniond::FromTwoVectors(Vec3<double>::UnitZ(), -x.r.normalized()).toRotationMatrix();
  const Vec3<double> sun = Eigen::AngleAxisd(0.5235987755982988, Vec3<double>::UnitZ()) * x.r.normalized();
  const Mat3<double> R_NB = dynamics::rotation_NB(4.0626e-4, 0.0);
  const Eigen::Matrix<double, 2, 512> noise = Eigen::Matrix<double, 2, 512>::Zero();
  sensors::CameraImage<double, 512> img;
  sensors::camera_image(cam, shape, map, x, R_NB, sun, noise, img);
  // How many landmarks reach the ray cast (pass the angle and image tests).
  const auto w = sensors::camera_view(cam, x, R_NB, sun);
  int rays = 0;
  for (int i = 0; i < map.size(); ++i) {
    const auto v = sensors::landmark_visibility(cam, shape, w, map.position[static_cast<size_t>(i)],
                                                map.normal[static_cast<size_t>(i)]);
    rays += v == sensors::Visibility::visible || v == sensors::Visibility::occluded;
  }
  std::printf("# %s: 500 landmarks, %d pass the angle and image tests (ray cast), %d seen\n", tag, rays,
              img.count);
  const double ns_img = cpu_ns_per_call(
      [&] {
        sensors::camera_image(cam, shape, map, x, R_NB, sun, noise, img);
        bench::keep(img.count);
      },
      200);
  bench::report((std::string("camera_500_landmarks_") + tag).c_str(), ns_img * 1e-3, "us");
  bench::report((std::string("camera_per_raycast_landmark_") + tag).c_str(), ns_img / std::max(rays, 1),
                "ns");

  // Worst case: every one of the 500 landmarks ray cast toward the camera (as if all passed the angle and
  // image tests; those on the far side are hidden by the body, so their rays traverse it).
  int hidden = 0;
  const double ns_all = cpu_ns_per_call(
      [&] {
        hidden = 0;
        for (int i = 0; i < map.size(); ++i) {
          const Vec3<double> p = map.position[static_cast<size_t>(i)], to = w.c_B - p;
          const double dist = to.norm();
          hidden += shape.any_hit(p, Vec3<double>(to / dist), cam.occlusion_tol, dist);
        }
        bench::keep(hidden);
      },
      100);
  std::printf("# %s: all 500 ray cast, %d hidden\n", tag, hidden);
  bench::report((std::string("raycast_500_landmarks_") + tag).c_str(), ns_all * 1e-3, "us");

  // One altimeter ray, boresight at the centre from a few hover points.
  sensors::Altimeter<double> alt;
  std::vector<State<double>> xs(16, x);
  for (size_t k = 0; k < xs.size(); ++k) {
    const Vec3<double> p =
        Eigen::AngleAxisd(0.4 * static_cast<double>(k), Vec3<double>(0.2, 1, 0.3).normalized()) * x.r;
    xs[k].r = p;
    xs[k].R = Eigen::Quaterniond::FromTwoVectors(Vec3<double>::UnitZ(), -p.normalized()).toRotationMatrix();
  }
  size_t k = 0;
  double sum = 0;
  const double ns_alt = cpu_ns_per_call(
      [&] {
        const auto ret = sensors::altimeter_predict(alt, shape, xs[k++ & 15], R_NB);
        sum += ret.range;
      },
      20000);
  bench::keep(sum);
  bench::report((std::string("altimeter_ray_") + tag).c_str(), ns_alt, "ns");
}

}  // namespace

int main() {
  const gravity::TriMesh m5000 = gravity::read_mesh(data_dir() + "/bennu_v20_spc_5000f.obj");
  const gravity::TriMesh m12288 = gravity::read_mesh(data_dir() + "/bennu_v20_spc_12288f.obj");
  run("bennu_5000f", m5000);
  run("bennu_12288f", m12288);
  run("bennu_196608f", subdivide(subdivide(m12288)));
  return 0;
}
