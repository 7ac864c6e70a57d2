// Bindings of the sensor models (issue 15): the shape with its BVH, the landmark map, the pinhole camera,
// the laser altimeter, the star tracker and the gyro, each usable on its own with numpy arrays batched over
// leading dimensions (every batched argument has the same leading shape, or none: it is then shared).
// Parameter errors come from the C++ validate() functions (ValueError naming the field).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/sensors/altimeter.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/gyro.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"
#include "tse3gnc/sensors/star_tracker.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using Shape = geometry::Shape<double>;
using Map = sensors::LandmarkMap<double>;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
constexpr int kMaxImage = 2048;  // landmarks per image through Python

// ---- batching: each argument is one item (shape = trailing) or a batch with the common leading shape ----
struct Arg {
  Array a;
  py::ssize_t n = 1;
  py::ssize_t size = 1;  // numbers per item
  bool batched = false;
  const double* at(py::ssize_t i) const { return a.data() + (batched ? i * size : 0); }
};

struct Batch {
  std::vector<py::ssize_t> lead;  // the common leading shape
  py::ssize_t n = 1;
  Arg add(py::handle obj, const char* name, const std::vector<py::ssize_t>& trailing) {
    Arg g;
    g.a = py_detail::to_array(obj, name);
    g.n = py_detail::require_trailing(g.a, trailing, name);
    py_detail::require_finite(g.a, name);
    for (auto t : trailing) g.size *= t;
    g.batched = g.a.ndim() > static_cast<py::ssize_t>(trailing.size());
    if (g.batched) {
      std::vector<py::ssize_t> l(g.a.shape(), g.a.shape() + g.a.ndim() - trailing.size());
      if (lead.empty() && n == 1 && !seen_) {
        lead = l, n = g.n, seen_ = true;
      } else if (l != lead) {
        throw py::value_error(std::string("argument '") + name + "' has leading shape " +
                              py_detail::shape_str(g.a) + ", which differs from the other batched arguments");
      }
    }
    return g;
  }
  Array out(const std::vector<py::ssize_t>& trailing) const {
    std::vector<py::ssize_t> s = lead;
    s.insert(s.end(), trailing.begin(), trailing.end());
    return Array(s);
  }

 private:
  bool seen_ = false;
};

Mat3<double> rot_at(const Arg& g, py::ssize_t i, const char* name) {
  const Mat3<double> R = Eigen::Map<const RowMat3>(g.at(i));
  if (!py_detail::is_rotation(R))
    throw py::value_error(std::string("argument '") + name + "' must hold rotation matrices (item " +
                          std::to_string(i) + " is not)");
  return R;
}
Vec3<double> v3_at(const Arg& g, py::ssize_t i) {
  return Eigen::Map<const Vec3<double>>(g.at(i));
}

State<double> pose(const Arg& R, const Arg& r, py::ssize_t i) {
  State<double> x;
  x.R = rot_at(R, i, "R");
  x.r = v3_at(r, i);
  return x;
}

std::string fspath(const py::object& obj, const char* name) {
  try {
    return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw py::type_error(std::string("argument '") + name + "' must be a str or os.PathLike path");
  }
}

gravity::TriMesh mesh_from_arrays(py::handle v_obj, py::handle f_obj) {
  Array v = py_detail::to_array(v_obj, "vertices");
  if (v.ndim() != 2 || v.shape(1) != 3)
    throw py::value_error("argument 'vertices' must have shape (V, 3), got " + py_detail::shape_str(v));
  py_detail::require_finite(v, "vertices");
  Array f = py_detail::to_array(f_obj, "faces");
  if (f.ndim() != 2 || f.shape(1) != 3)
    throw py::value_error("argument 'faces' must have shape (F, 3) of vertex indices, got " +
                          py_detail::shape_str(f));
  gravity::TriMesh m;
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    m.vertices.emplace_back(v.data()[3 * i], v.data()[3 * i + 1], v.data()[3 * i + 2]);
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      const double d = f.data()[3 * i + k];
      if (!(d == std::floor(d)) || d < 0 || d > 2147483647.0)
        throw py::value_error("argument 'faces' must hold non-negative integer vertex indices (face " +
                              std::to_string(i) + ")");
      t[static_cast<size_t>(k)] = static_cast<int>(d);
    }
    m.faces.push_back(t);
  }
  return m;
}

Array vec3_list(const std::vector<Vec3<double>>& v) {
  Array out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  for (size_t i = 0; i < v.size(); ++i) Eigen::Map<Vec3<double>>(out.mutable_data() + 3 * i) = v[i];
  return out;
}

std::vector<Vec3<double>> vec3_from(py::handle obj, const char* name, py::ssize_t n) {
  Array a = py_detail::to_array(obj, name);
  if (a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) != n)
    throw py::value_error(std::string("argument '") + name + "' must have shape (" + std::to_string(n) +
                          ", 3), got " + py_detail::shape_str(a));
  std::vector<Vec3<double>> v(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i)
    v[static_cast<size_t>(i)] = Eigen::Map<const Vec3<double>>(a.data() + 3 * i);
  return v;
}

template <class T>
T validated(T t) {
  t.validate();
  return t;
}

}  // namespace

void bind_sensors(py::module_ m) {
  // ---- shape ------------------------------------------------------------------------------------------
  py::class_<Shape>(m, "Shape",
                    "Triangle mesh of the body (frame B) with a bounding-volume hierarchy for ray casts.")
      .def(py::init([](py::handle v, py::handle f) { return Shape(mesh_from_arrays(v, f)); }),
           py::arg("vertices"), py::arg("faces"),
           "From arrays (V, 3) and (F, 3); the mesh must be closed and outward (check_mesh).")
      .def_static(
          "from_file", [](const py::object& p) { return Shape::from_file(fspath(p, "path")); },
          py::arg("path"), "From an OBJ or ASCII PLY file (the polyhedron gravity's reader).")
      .def_static(
          "ellipsoid",
          [](double a, double b, double c, int level) { return Shape::ellipsoid(a, b, c, level); },
          py::arg("a"), py::arg("b"), py::arg("c"), py::arg("level") = 4,
          "Icosphere tessellation (20 * 4**level faces) of the ellipsoid with semi-axes a, b, c [m].")
      .def_property_readonly("face_count", &Shape::face_count)
      .def_property_readonly("depth", &Shape::depth, "BVH depth.")
      .def_property_readonly("normals",
                             [](const Shape& s) {
                               std::vector<Vec3<double>> v(static_cast<size_t>(s.face_count()));
                               for (int f = 0; f < s.face_count(); ++f)
                                 v[static_cast<size_t>(f)] = s.normal(f);
                               return vec3_list(v);
                             })
      .def(
          "first_hit",
          [](const Shape& s, py::handle o_obj, py::handle d_obj, double t_min, double t_max) {
            Batch b;
            const Arg o = b.add(o_obj, "origin", {3}), d = b.add(d_obj, "direction", {3});
            Array t = b.out({});
            py::array_t<int> face(b.lead);
            double* pt = t.mutable_data();
            int* pf = face.mutable_data();
            {
              py::gil_scoped_release nogil;
              for (py::ssize_t i = 0; i < b.n; ++i) {
                const auto h = s.first_hit(v3_at(o, i), v3_at(d, i), t_min, t_max);
                pt[i] = h.hit() ? h.t : std::numeric_limits<double>::quiet_NaN();
                pf[i] = h.face;
              }
            }
            return py::make_tuple(t, face);
          },
          py::arg("origin"), py::arg("direction"), py::arg("t_min") = 0.0,
          py::arg("t_max") = std::numeric_limits<double>::infinity(),
          "Nearest hit of origin + t direction, (..., 3) each -> (t (...), NaN if none; face (...), -1 if "
          "none).")
      .def(
          "any_hit",
          [](const Shape& s, py::handle o_obj, py::handle d_obj, double t_min, double t_max) {
            Batch b;
            const Arg o = b.add(o_obj, "origin", {3}), d = b.add(d_obj, "direction", {3});
            py::array_t<bool> out(b.lead);
            bool* p = out.mutable_data();
            for (py::ssize_t i = 0; i < b.n; ++i) p[i] = s.any_hit(v3_at(o, i), v3_at(d, i), t_min, t_max);
            return out;
          },
          py::arg("origin"), py::arg("direction"), py::arg("t_min"), py::arg("t_max"),
          "Whether the segment t in [t_min, t_max] meets the surface: (..., 3) -> bool (...).");

  // ---- landmark map -----------------------------------------------------------------------------------
  py::class_<Map>(m, "LandmarkMap", "Surface landmarks (id, position and outward unit normal in B).")
      .def(py::init([](const std::vector<long>& ids, py::handle p, py::handle n) {
             Map mp;
             mp.id = ids;
             mp.position = vec3_from(p, "positions", static_cast<py::ssize_t>(ids.size()));
             mp.normal = vec3_from(n, "normals", static_cast<py::ssize_t>(ids.size()));
             mp.validate();
             return mp;
           }),
           py::arg("ids"), py::arg("positions"), py::arg("normals"))
      .def_static("generate", &Map::generate, py::arg("shape"), py::arg("count"), py::arg("seed") = 0,
                  "count landmarks spread evenly over the shape (farthest-point selection), from a seed.")
      .def_static(
          "read", [](const py::object& p) { return Map::read(fspath(p, "path")); }, py::arg("path"),
          "Read 'id x y z nx ny nz' lines ('#' comments).")
      .def(
          "write", [](const Map& mp, const py::object& p) { mp.write(fspath(p, "path")); }, py::arg("path"))
      .def("perturbed", &Map::perturbed, py::arg("sigma"), py::arg("seed") = 0,
           "A copy with positions + N(0, sigma^2 I) [m] (the map error).")
      .def("__len__", &Map::size)
      .def_property_readonly("ids",
                             [](const Map& mp) {
                               return py::array_t<long>(static_cast<py::ssize_t>(mp.id.size()), mp.id.data());
                             })
      .def_property_readonly("positions", [](const Map& mp) { return vec3_list(mp.position); })
      .def_property_readonly("normals", [](const Map& mp) { return vec3_list(mp.normal); });

  // ---- camera -----------------------------------------------------------------------------------------
  using Cam = sensors::Camera<double>;
  py::class_<Cam>(m, "Camera", "Pinhole camera (C: x right, y down, z boresight), mounted by R_SC at t_S.")
      .def(py::init([](double fx, double fy, double cx, double cy, int width, int height, py::handle R_SC,
                       py::handle t_S, double sigma_px, double max_emission, double max_incidence,
                       double occlusion_tol) {
             Cam c;
             c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy, c.width = width, c.height = height;
             c.R_SC = py_detail::fixed<3, 3>(R_SC, "R_SC");
             c.t_S = py_detail::fixed<3, 1>(t_S, "t_S");
             c.sigma_px = sigma_px, c.max_emission = max_emission, c.max_incidence = max_incidence;
             c.occlusion_tol = occlusion_tol;
             return validated(c);
           }),
           py::arg("fx"), py::arg("fy"), py::arg("cx"), py::arg("cy"), py::arg("width"), py::arg("height"),
           py::arg("R_SC") = Mat3<double>(Mat3<double>::Identity()),
           py::arg("t_S") = Vec3<double>(Vec3<double>::Zero()), py::arg("sigma_px") = 0.5,
           py::arg("max_emission") = 1.2217304763960306, py::arg("max_incidence") = 1.3962634015954636,
           py::arg("occlusion_tol") = 0.5)
      .def_readonly("fx", &Cam::fx)
      .def_readonly("fy", &Cam::fy)
      .def_readonly("sigma_px", &Cam::sigma_px)
      .def(
          "predict",
          [](const Cam& c, py::handle R_obj, py::handle r_obj, py::handle p_obj) {
            Batch b;
            const Arg R = b.add(R_obj, "R", {3, 3}), r = b.add(r_obj, "r", {3}), p = b.add(p_obj, "p_N", {3});
            Array out = b.out({2});
            for (py::ssize_t i = 0; i < b.n; ++i)
              Eigen::Map<sensors::Vec2<double>>(out.mutable_data() + 2 * i) =
                  sensors::camera_predict(c, pose(R, r, i), v3_at(p, i));
            return out;
          },
          py::arg("R"), py::arg("r"), py::arg("p_N"),
          "Noise-free pixel (..., 2) of the landmark p_N (in N) from the pose (R (S to N), r in N).")
      .def(
          "jacobian",
          [](const Cam& c, py::handle R_obj, py::handle r_obj, py::handle p_obj) {
            Batch b;
            const Arg R = b.add(R_obj, "R", {3, 3}), r = b.add(r_obj, "r", {3}), p = b.add(p_obj, "p_N", {3});
            Array out = b.out({2, 12});
            for (py::ssize_t i = 0; i < b.n; ++i)
              Eigen::Map<Eigen::Matrix<double, 2, 12, Eigen::RowMajor>>(out.mutable_data() + 24 * i) =
                  sensors::camera_jacobian(c, pose(R, r, i), v3_at(p, i));
            return out;
          },
          py::arg("R"), py::arg("r"), py::arg("p_N"),
          "d pixel / d xi (..., 2, 12), xi = [Theta, rho, d_omega, d_v] of the TSE(3) retraction.")
      .def(
          "image",
          [](const Cam& c, const Shape& s, const Map& mp, py::handle R_obj, py::handle r_obj,
             py::handle RNB_obj, py::handle sun_obj, py::object noise_obj) {
            if (mp.size() > kMaxImage)
              throw py::value_error("argument 'landmarks': at most " + std::to_string(kMaxImage) +
                                    " landmarks through Python, got " + std::to_string(mp.size()));
            Batch b;
            const Arg R = b.add(R_obj, "R", {3, 3}), r = b.add(r_obj, "r", {3}),
                      RNB = b.add(RNB_obj, "R_NB", {3, 3}), sun = b.add(sun_obj, "sun_N", {3});
            const py::ssize_t L = mp.size();
            Arg noise;
            const bool has_noise = !noise_obj.is_none();
            if (has_noise) noise = b.add(noise_obj, "noise", {L, 2});
            py::array_t<int> index(b.out({L}).request().shape), count(b.lead),
                vis(b.out({L}).request().shape);
            Array pixel = b.out({L, 2});
            auto img = std::make_unique<sensors::CameraImage<double, kMaxImage>>();
            auto nz = std::make_unique<Eigen::Matrix<double, 2, kMaxImage>>();
            nz->setZero();
            for (py::ssize_t i = 0; i < b.n; ++i) {
              if (has_noise)
                for (py::ssize_t k = 0; k < L; ++k)
                  nz->col(k) = Eigen::Map<const sensors::Vec2<double>>(noise.at(i) + 2 * k);
              const State<double> x = pose(R, r, i);
              const Mat3<double> R_NB = rot_at(RNB, i, "R_NB");
              const Vec3<double> sN = v3_at(sun, i);
              if (!(sN.norm() > 0)) throw py::value_error("argument 'sun_N' must be non-zero");
              sensors::camera_image(c, s, mp, x, R_NB, sN, *nz, *img);
              count.mutable_data()[i] = img->count;
              int* pi = index.mutable_data() + i * L;
              double* pp = pixel.mutable_data() + i * 2 * L;
              for (py::ssize_t k = 0; k < L; ++k) {
                pi[k] = k < img->count ? img->index[static_cast<size_t>(k)] : -1;
                pp[2 * k] = k < img->count ? img->pixel(0, k) : std::numeric_limits<double>::quiet_NaN();
                pp[2 * k + 1] = k < img->count ? img->pixel(1, k) : std::numeric_limits<double>::quiet_NaN();
              }
              const auto w = sensors::camera_view(c, x, R_NB, sN);
              int* pv = vis.mutable_data() + i * L;
              for (py::ssize_t k = 0; k < L; ++k)
                pv[k] = static_cast<int>(sensors::landmark_visibility(
                    c, s, w, mp.position[static_cast<size_t>(k)], mp.normal[static_cast<size_t>(k)]));
            }
            py::dict d;
            d["count"] = count, d["index"] = index, d["pixel"] = pixel, d["visibility"] = vis;
            return d;
          },
          py::arg("shape"), py::arg("landmarks"), py::arg("R"), py::arg("r"), py::arg("R_NB"),
          py::arg("sun_N"), py::arg("noise") = py::none(),
          "Simulated image(s): dict of count (...), index (..., L) of the landmarks seen (-1 padded), pixel\n"
          "(..., L, 2) (NaN padded; + sigma_px * noise, standard-normal draws (..., L, 2), if given) and\n"
          "visibility (..., L): 0 visible, 1 emission, 2 incidence, 3 behind, 4 outside_image, 5 occluded.");

  // ---- laser altimeter --------------------------------------------------------------------------------
  using Alt = sensors::Altimeter<double>;
  py::class_<Alt>(m, "Altimeter",
                  "Laser altimeter: range along boresight_S from t_S to the first surface hit.")
      .def(py::init([](py::handle bore, py::handle t_S, double max_range, double sigma) {
             Alt a;
             a.boresight_S = py_detail::fixed<3, 1>(bore, "boresight_S");
             a.t_S = py_detail::fixed<3, 1>(t_S, "t_S");
             a.max_range = max_range, a.sigma = sigma;
             return validated(a);
           }),
           py::arg("boresight_S") = Vec3<double>(Vec3<double>::UnitZ()),
           py::arg("t_S") = Vec3<double>(Vec3<double>::Zero()), py::arg("max_range") = 7000.0,
           py::arg("sigma") = 0.1)
      .def(
          "measure",
          [](const Alt& a, const Shape& s, py::handle R_obj, py::handle r_obj, py::handle RNB_obj,
             py::object n_obj) {
            Batch b;
            const Arg R = b.add(R_obj, "R", {3, 3}), r = b.add(r_obj, "r", {3}),
                      RNB = b.add(RNB_obj, "R_NB", {3, 3});
            Arg n;
            const bool has_n = !n_obj.is_none();
            if (has_n) n = b.add(n_obj, "noise", {});
            Array range = b.out({}), H = b.out({12});
            py::array_t<int> face(b.lead);
            for (py::ssize_t i = 0; i < b.n; ++i) {
              const State<double> x = pose(R, r, i);
              const Mat3<double> R_NB = rot_at(RNB, i, "R_NB");
              const auto ret = has_n ? sensors::altimeter_measure(a, s, x, R_NB, *n.at(i))
                                     : sensors::altimeter_predict(a, s, x, R_NB);
              range.mutable_data()[i] = ret.range;
              face.mutable_data()[i] = ret.face;
              Eigen::Map<Eigen::Matrix<double, 1, 12>>(H.mutable_data() + 12 * i) =
                  sensors::altimeter_jacobian(a, s, x, R_NB, ret);
            }
            py::dict d;
            d["range"] = range, d["face"] = face, d["jacobian"] = H;
            return d;
          },
          py::arg("shape"), py::arg("R"), py::arg("r"), py::arg("R_NB"), py::arg("noise") = py::none(),
          "Returns dict of range (...) [m] (NaN: no return; + sigma * noise if given), face (...) and the\n"
          "Jacobian d range / d xi (..., 12) of the noise-free range (zero without a return).");

  // ---- star tracker -----------------------------------------------------------------------------------
  using ST = sensors::StarTracker<double>;
  py::class_<ST>(m, "StarTracker", "Star tracker: attitude of the tracker frame T (boresight T z) in N.")
      .def(py::init([](py::handle R_ST, py::handle mis, double sc, double sb) {
             ST st;
             st.R_ST = py_detail::fixed<3, 3>(R_ST, "R_ST");
             st.misalignment = py_detail::fixed<3, 1>(mis, "misalignment");
             st.sigma_cross = sc, st.sigma_boresight = sb;
             return validated(st);
           }),
           py::arg("R_ST") = Mat3<double>(Mat3<double>::Identity()),
           py::arg("misalignment") = Vec3<double>(Vec3<double>::Zero()),
           py::arg("sigma_cross") = 5 * 4.84813681109536e-6,
           py::arg("sigma_boresight") = 40 * 4.84813681109536e-6)
      .def_property_readonly("covariance",
                             [](const ST& st) { return Mat3<double>(sensors::star_tracker_covariance(st)); })
      .def_property_readonly(
          "jacobian",
          [](const ST& st) {
            return Eigen::Matrix<double, 3, 12>(sensors::star_tracker_jacobian(st, State<double>{}));
          })
      .def(
          "measure",
          [](const ST& st, py::handle R_obj, py::object n_obj) {
            Batch b;
            const Arg R = b.add(R_obj, "R", {3, 3});
            Arg n;
            const bool has_n = !n_obj.is_none();
            if (has_n) n = b.add(n_obj, "noise", {3});
            Array out = b.out({3, 3});
            for (py::ssize_t i = 0; i < b.n; ++i) {
              State<double> x;
              x.R = rot_at(R, i, "R");
              Eigen::Map<RowMat3>(out.mutable_data() + 9 * i) =
                  has_n ? sensors::star_tracker_measure(st, x, v3_at(n, i))
                        : sensors::star_tracker_predict(st, x);
            }
            return out;
          },
          py::arg("R"), py::arg("noise") = py::none(),
          "R_NT (..., 3, 3): R R_ST without noise (the filter's prediction), or with the misalignment and\n"
          "the noise diag(sigma_cross, sigma_cross, sigma_boresight) * noise (standard-normal draws (..., "
          "3)).")
      .def_static(
          "residual",
          [](py::handle zm_obj, py::handle zp_obj) {
            Batch b;
            const Arg zm = b.add(zm_obj, "z_meas", {3, 3}), zp = b.add(zp_obj, "z_pred", {3, 3});
            Array out = b.out({3});
            for (py::ssize_t i = 0; i < b.n; ++i)
              Eigen::Map<Vec3<double>>(out.mutable_data() + 3 * i) =
                  sensors::star_tracker_residual<double>(rot_at(zm, i, "z_meas"), rot_at(zp, i, "z_pred"));
            return out;
          },
          py::arg("z_meas"), py::arg("z_pred"), "log(z_pred^T z_meas) (..., 3), in T.");

  // ---- gyro -------------------------------------------------------------------------------------------
  using Gy = sensors::Gyro<double>;
  py::class_<Gy>(m, "Gyro", "Rate gyro in S: white noise (ARW) and a random-walk bias (RRW).")
      .def(py::init([](double arw, double rrw, double b0) {
             Gy g;
             g.arw = arw, g.rrw = rrw, g.initial_bias_sigma = b0;
             return validated(g);
           }),
           py::arg("arw"), py::arg("rrw"), py::arg("initial_bias_sigma") = 0.0)
      .def_readonly("arw", &Gy::arw)
      .def_readonly("rrw", &Gy::rrw)
      .def(
          "covariance",
          [](const Gy& g, double dt) {
            return Mat3<double>(sensors::gyro_covariance(g, py_detail::positive(dt, "dt")));
          },
          py::arg("dt"))
      .def(
          "bias_process_covariance",
          [](const Gy& g, double dt) {
            return Mat3<double>(sensors::gyro_bias_process_covariance(g, py_detail::positive(dt, "dt")));
          },
          py::arg("dt"))
      .def(
          "measure",
          [](const Gy& g, py::handle w_obj, py::handle b_obj, py::handle n_obj, double dt) {
            py_detail::positive(dt, "dt");
            Batch b;
            const Arg w = b.add(w_obj, "omega", {3}), bias = b.add(b_obj, "bias", {3}),
                      n = b.add(n_obj, "noise", {3});
            Array out = b.out({3});
            for (py::ssize_t i = 0; i < b.n; ++i) {
              State<double> x;
              x.omega = v3_at(w, i);
              Eigen::Map<Vec3<double>>(out.mutable_data() + 3 * i) =
                  sensors::gyro_measure(g, x, v3_at(bias, i), v3_at(n, i), dt);
            }
            return out;
          },
          py::arg("omega"), py::arg("bias"), py::arg("noise"), py::arg("dt"),
          "omega + bias + arw / sqrt(dt) * noise (..., 3).")
      .def(
          "bias_step",
          [](const Gy& g, py::handle b_obj, py::handle n_obj, double dt) {
            py_detail::positive(dt, "dt");
            Batch b;
            const Arg bias = b.add(b_obj, "bias", {3}), n = b.add(n_obj, "noise", {3});
            Array out = b.out({3});
            for (py::ssize_t i = 0; i < b.n; ++i)
              Eigen::Map<Vec3<double>>(out.mutable_data() + 3 * i) =
                  sensors::gyro_bias_step(g, v3_at(bias, i), v3_at(n, i), dt);
            return out;
          },
          py::arg("bias"), py::arg("noise"), py::arg("dt"), "bias + rrw * sqrt(dt) * noise (..., 3).");
}

}  // namespace tse3gnc
