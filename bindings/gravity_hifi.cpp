// Bindings of the high-fidelity environment: spherical harmonics, polyhedron gravity and solar radiation
// pressure (issue 9). Numpy in and out, batched over leading dimensions, arguments validated here with
// errors that name the argument.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/gravity/polyhedron.hpp"
#include "tse3gnc/dynamics/gravity/sh_file.hpp"
#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"
#include "tse3gnc/dynamics/srp.hpp"

namespace tse3gnc {
namespace {

namespace py = pybind11;
using py_detail::Array;
using SH = gravity::SphericalHarmonics<double>;  // the Model's type (degree <= 48)
using Poly = gravity::Polyhedron<double>;

// ---- batched field evaluation: x of shape (3,) or (..., 3)
// -------------------------------------------------
template <class F>
py::object batch_potential(const F& f, py::handle x_obj) {
  Array x = py_detail::to_array(x_obj, "x");
  const py::ssize_t n = py_detail::require_trailing(x, {3}, "x");
  py_detail::require_finite(x, "x");
  Array out = py_detail::make_like(x, 1, {});
  const double* px = x.data();
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < n; ++i) po[i] = f.potential(Eigen::Map<const Vec3<double>>(px + 3 * i));
  }
  if (x.ndim() == 1) return py::float_(po[0]);
  return std::move(out);
}

template <class F>
Array batch_acceleration(const F& f, py::handle x_obj) {
  Array x = py_detail::to_array(x_obj, "x");
  const py::ssize_t n = py_detail::require_trailing(x, {3}, "x");
  py_detail::require_finite(x, "x");
  Array out = py_detail::make_like(x, 1, {3});
  const double* px = x.data();
  double* po = out.mutable_data();
  py::gil_scoped_release nogil;
  for (py::ssize_t i = 0; i < n; ++i)
    Eigen::Map<Vec3<double>>(po + 3 * i) = f.acceleration(Eigen::Map<const Vec3<double>>(px + 3 * i));
  return out;
}

template <class F>
Array batch_hessian(const F& f, py::handle x_obj) {
  Array x = py_detail::to_array(x_obj, "x");
  const py::ssize_t n = py_detail::require_trailing(x, {3}, "x");
  py_detail::require_finite(x, "x");
  Array out = py_detail::make_like(x, 1, {3, 3});
  const double* px = x.data();
  double* po = out.mutable_data();
  py::gil_scoped_release nogil;
  for (py::ssize_t i = 0; i < n; ++i)
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(po + 9 * i) =
        f.hessian(Eigen::Map<const Vec3<double>>(px + 3 * i));
  return out;
}

template <class Fn>
py::object batch_scalar(py::handle x_obj, Fn&& fn, bool as_bool) {
  Array x = py_detail::to_array(x_obj, "x");
  const py::ssize_t n = py_detail::require_trailing(x, {3}, "x");
  py_detail::require_finite(x, "x");
  std::vector<py::ssize_t> shape(x.shape(), x.shape() + x.ndim() - 1);
  const double* px = x.data();
  if (as_bool) {
    py::array_t<bool> out(shape);
    bool* po = out.mutable_data();
    {
      py::gil_scoped_release nogil;
      for (py::ssize_t i = 0; i < n; ++i) po[i] = fn(Eigen::Map<const Vec3<double>>(px + 3 * i)) != 0.0;
    }
    if (x.ndim() == 1) return py::bool_(po[0]);
    return std::move(out);
  }
  Array out(shape);
  double* po = out.mutable_data();
  {
    py::gil_scoped_release nogil;
    for (py::ssize_t i = 0; i < n; ++i) po[i] = fn(Eigen::Map<const Vec3<double>>(px + 3 * i));
  }
  if (x.ndim() == 1) return py::float_(po[0]);
  return std::move(out);
}

template <class Cls, class F>
void def_field_methods(Cls& cls) {
  cls.def(
         "potential", [](const F& f, py::handle x) { return batch_potential(f, x); }, py::arg("x"),
         "Potential U > 0 [m^2/s^2] at x in B, shape (3,) -> float or (..., 3) -> (...).")
      .def(
          "acceleration", [](const F& f, py::handle x) { return batch_acceleration(f, x); }, py::arg("x"),
          "Acceleration a = grad U [m/s^2] at x in B: (..., 3) -> (..., 3).")
      .def(
          "hessian", [](const F& f, py::handle x) { return batch_hessian(f, x); }, py::arg("x"),
          "Hessian of U [1/s^2] at x in B (the gravity-gradient torque of Eq. 20 generalised): (..., 3) -> "
          "(..., 3, 3).")
      .def(
          "inside",
          [](const F& f, py::handle x) {
            return batch_scalar(
                x, [&](const Vec3<double>& p) { return f.inside(p) ? 1.0 : 0.0; }, true);
          },
          py::arg("x"),
          "True where the model is not valid / the point is inside the body: (..., 3) -> (...).")
      .def_property_readonly("mu", &F::mu, "GM of the body [m^3/s^2].");
}

// ---- argument helpers -------------------------------------------------------------------------------------
Eigen::MatrixXd square_matrix(py::handle obj, const char* name) {
  Array a = py_detail::to_array(obj, name);
  if (a.ndim() != 2 || a.shape(0) != a.shape(1) || a.shape(0) < 1)
    throw py::value_error(std::string("argument '") + name + "' must have shape (N+1, N+1), got " +
                          py_detail::shape_str(a));
  py_detail::require_finite(a, name);
  Eigen::MatrixXd M(a.shape(0), a.shape(1));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) M(i, j) = a.data()[i * a.shape(1) + j];
  return M;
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
      if (!(d == std::floor(d)) || d < -2147483648.0 || d > 2147483647.0)
        throw py::value_error("argument 'faces' must hold integer vertex indices (face " + std::to_string(i) +
                              ")");
      t[static_cast<size_t>(k)] = static_cast<int>(d);
    }
    m.faces.push_back(t);
  }
  return m;
}

std::optional<double> opt_number(const py::object& obj, const char* name) {
  if (obj.is_none()) return std::nullopt;
  try {
    return obj.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string("argument '") + name + "' must be a number or None");
  }
}

Poly make_poly(const gravity::TriMesh& m, const py::object& mu_obj, const py::object& density_obj, double G) {
  const std::optional<double> mu = opt_number(mu_obj, "mu"), density = opt_number(density_obj, "density");
  if (mu.has_value() == density.has_value())
    throw py::value_error("give exactly one of 'mu' [m^3/s^2] or 'density' [kg/m^3]");
  if (mu) return Poly::from_mu(m, py_detail::positive(*mu, "mu"));
  return Poly::from_density(m, py_detail::positive(*density, "density"), py_detail::positive(G, "G"));
}

// A str or os.PathLike path.
std::string fspath(const py::object& obj, const char* name) {
  try {
    return py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw py::type_error(std::string("argument '") + name + "' must be a str or os.PathLike path");
  }
}

void require_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    PyErr_SetString(PyExc_FileNotFoundError, ("no such file: '" + path + "'").c_str());
    throw py::error_already_set();
  }
}

// SRP: R (3, 3) or (..., 3, 3); sun_dir (3,) or (..., 3) with the same leading shape -> (..., 6).
template <class Model>
Array batch_wrench(const Model& model, py::handle R_obj, py::handle s_obj, double distance) {
  py_detail::positive(distance, "distance");
  Array R = py_detail::to_array(R_obj, "R");
  const py::ssize_t n = py_detail::require_trailing(R, {3, 3}, "R");
  py_detail::require_finite(R, "R");
  Array s = py_detail::to_array(s_obj, "sun_dir");
  const py::ssize_t ns = py_detail::require_trailing(s, {3}, "sun_dir");
  py_detail::require_finite(s, "sun_dir");
  if (!(s.ndim() == 1 || ns == n))
    throw py::value_error(
        "argument 'sun_dir' must have shape (3,) or the leading shape of 'R' plus (3,), got " +
        py_detail::shape_str(s));
  for (py::ssize_t i = 0; i < n; ++i) {
    const Mat3<double> Ri = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data() + 9 * i);
    if (!py_detail::is_rotation(Ri))
      throw py::value_error("argument 'R' must hold rotation matrices (R^T R = I, det R = 1 within 1e-6)");
    const Eigen::Map<const Vec3<double>> si(s.data() + (s.ndim() == 1 ? 0 : 3 * i));
    if (!(si.norm() > 0)) throw py::value_error("argument 'sun_dir' must be non-zero");
  }
  Array out = py_detail::make_like(R, 2, {6});
  double* po = out.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Mat3<double> Ri = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data() + 9 * i);
    const Vec3<double> si = Eigen::Map<const Vec3<double>>(s.data() + (s.ndim() == 1 ? 0 : 3 * i));
    Eigen::Map<Vec6<double>>(po + 6 * i) = model.wrench(Ri, si, distance);
  }
  return out;
}

Eigen::VectorXd per_facet(py::handle obj, const char* name, py::ssize_t nf) {
  Array a = py_detail::to_array(obj, name);
  py_detail::require_finite(a, name);
  Eigen::VectorXd v(nf);
  if (a.ndim() == 0) {
    v.setConstant(a.data()[0]);
  } else if (a.ndim() == 1 && a.shape(0) == nf) {
    for (py::ssize_t i = 0; i < nf; ++i) v(i) = a.data()[i];
  } else {
    throw py::value_error(std::string("argument '") + name + "' must be a number or have shape (" +
                          std::to_string(nf) + ",), got " + py_detail::shape_str(a));
  }
  return v;
}

// A TriMesh as numpy arrays (vertices (V, 3) float64, faces (F, 3) int32).
py::tuple mesh_arrays(const gravity::TriMesh& mesh) {
  py::array_t<double> V({static_cast<py::ssize_t>(mesh.vertices.size()), py::ssize_t{3}});
  py::array_t<int> F({static_cast<py::ssize_t>(mesh.faces.size()), py::ssize_t{3}});
  auto v = V.mutable_unchecked<2>();
  auto f = F.mutable_unchecked<2>();
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = mesh.vertices[i](k);
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) f(static_cast<py::ssize_t>(i), k) = mesh.faces[i][static_cast<size_t>(k)];
  return py::make_tuple(V, F);
}

}  // namespace

void bind_gravity_hifi(py::module_ m) {
  // ---- spherical harmonics ------------------------------------------------------------------------------
  py::class_<SH> sh(
      m, "SphericalHarmonics",
      "Spherical-harmonic gravity of degree and order N <= 48 (beyond the paper's C20/C22, Eq. 15-16):\n"
      "U = mu/R sum_nm (C_nm V_nm + S_nm W_nm) with (R/r)^(n+1) P_nm(sin phi) e^(i m lambda), no\n"
      "Condon-Shortley phase; degree 2 equals Degree2. Cunningham recursion (no pole singularity).");
  sh.def(py::init([](double mu, double r_ref, py::handle C, py::handle S, bool normalized) {
           py_detail::positive(mu, "mu");
           py_detail::positive(r_ref, "r_ref");
           const Eigen::MatrixXd Cm = square_matrix(C, "C"), Sm = square_matrix(S, "S");
           if (Sm.rows() != Cm.rows())
             throw py::value_error("argument 'S' must have the shape of 'C', (" + std::to_string(Cm.rows()) +
                                   ", " + std::to_string(Cm.rows()) + ")");
           if (Cm.rows() - 1 > SH::max_degree)
             throw py::value_error("argument 'C': degree " + std::to_string(Cm.rows() - 1) + " exceeds 48");
           return SH(mu, r_ref, Cm, Sm, normalized);
         }),
         py::arg("mu"), py::arg("r_ref"), py::arg("C"), py::arg("S"), py::arg("normalized") = false,
         "C, S: (N+1, N+1) arrays indexed [n, m] (m <= n used); C[0, 0] = 1. normalized: fully normalized (4 "
         "pi).")
      .def_static(
          "from_file",
          [](const py::object& path_obj, int max_degree) {
            const std::string path = fspath(path_obj, "path");
            require_file(path);
            const gravity::ShCoefficients c = gravity::read_sh_file(path, max_degree);
            if (c.degree() > SH::max_degree)
              throw py::value_error("coefficient file '" + path + "': degree " + std::to_string(c.degree()) +
                                    " exceeds 48 (pass max_degree)");
            return SH(c.mu, c.r_ref, c.C, c.S, c.normalized);
          },
          py::arg("path"), py::arg("max_degree") = -1,
          "Read a coefficient file: header lines 'r_ref <m>', 'mu <m^3/s^2>', 'normalized 0|1', then 'n m "
          "Cnm Snm'.")
      .def_property_readonly("r_ref", &SH::r_ref, "Reference radius [m].")
      .def_property_readonly("degree", &SH::degree, "Maximum degree N.");
  def_field_methods<decltype(sh), SH>(sh);

  // ---- meshes as arrays: the reader the polyhedron field uses, and the ellipsoid mesh (for drawing the
  // body: tse3gnc.view_data) -------------------------------------------------------------------------------
  m.def(
      "read_mesh",
      [](const py::object& path_obj) {
        const std::string path = fspath(path_obj, "path");
        require_file(path);
        return mesh_arrays(gravity::read_mesh(path));
      },
      py::arg("path"),
      "Read an OBJ or ASCII PLY mesh as (vertices (V, 3) [file units], faces (F, 3) 0-based int32), without\n"
      "the closedness checks of Polyhedron (a display mesh need not be a valid gravity mesh).");
  m.def(
      "ellipsoid_mesh",
      [](double a, double b, double c, int level) {
        py_detail::positive(a, "a");
        py_detail::positive(b, "b");
        py_detail::positive(c, "c");
        if (level < 0 || level > 7)
          throw py::value_error("argument 'level' must be in 0..7, got " + std::to_string(level));
        return mesh_arrays(gravity::ellipsoid_mesh(a, b, c, level));
      },
      py::arg("a"), py::arg("b"), py::arg("c"), py::arg("level"),
      "Icosphere mesh of the ellipsoid with semi-axes a, b, c (level k: 20 * 4^k faces) as (vertices, "
      "faces).");

  // ---- polyhedron ---------------------------------------------------------------------------------------
  py::class_<Poly> poly(
      m, "Polyhedron",
      "Exact gravity of a homogeneous polyhedron (Werner & Scheeres 1997): edge and face dyads,\n"
      "the 1/r_e log terms and the face solid angles; valid inside and outside the body.");
  poly.def(py::init([](py::handle vertices, py::handle faces, py::object mu, py::object density, double G) {
             return make_poly(mesh_from_arrays(vertices, faces), mu, density, G);
           }),
           py::arg("vertices"), py::arg("faces"), py::arg("mu") = py::none(), py::arg("density") = py::none(),
           py::arg("G") = Poly::G_SI,
           "vertices (V, 3) [m] in B, faces (F, 3) 0-based vertex indices, counter-clockwise seen from "
           "outside;\n"
           "exactly one of mu [m^3/s^2] or density [kg/m^3]. The mesh must be closed, consistently outward\n"
           "oriented and non-degenerate (ValueError naming the first problem).")
      .def_static(
          "from_file",
          [](const py::object& path_obj, py::object mu, py::object density, double G) {
            const std::string path = fspath(path_obj, "path");
            require_file(path);
            return make_poly(gravity::read_mesh(path), mu, density, G);
          },
          py::arg("path"), py::arg("mu") = py::none(), py::arg("density") = py::none(),
          py::arg("G") = Poly::G_SI, "Read an OBJ or ASCII PLY mesh (units of the file: metres).")
      .def_property_readonly("volume", &Poly::volume, "Enclosed volume [m^3].")
      .def_property_readonly("G_rho", &Poly::G_rho, "G times the density [1/s^2].")
      .def_property_readonly(
          "center_of_mass", [](const Poly& p) { return Vec3<double>(p.center_of_mass()); },
          "Centre of mass of the homogeneous body in the mesh frame (should be ~0 in B).")
      .def_property_readonly("num_vertices", &Poly::num_vertices)
      .def_property_readonly("num_faces", &Poly::num_faces)
      .def_property_readonly("num_edges", &Poly::num_edges)
      .def(
          "laplacian",
          [](const Poly& p, py::handle x) {
            return batch_scalar(
                x, [&](const Vec3<double>& q) { return p.laplacian(q); }, false);
          },
          py::arg("x"),
          "Laplacian of U, -G rho sum omega_f: 0 outside, -4 pi G rho inside. (..., 3) -> (...).")
      .def(
          "solid_angle_sum",
          [](const Poly& p, py::handle x) {
            return batch_scalar(
                x, [&](const Vec3<double>& q) { return p.solid_angle_sum(q); }, false);
          },
          py::arg("x"), "Sum of the faces' signed solid angles: 4 pi inside, 0 outside.");
  def_field_methods<decltype(poly), Poly>(poly);

  // ---- solar radiation pressure -------------------------------------------------------------------------
  m.attr("AU") = srp::kAU;
  m.attr("P_SUN_1AU") = srp::kP1AU;
  py::class_<srp::Cannonball<double>>(
      m, "SrpCannonball",
      "Cannonball SRP: F = -P(d) Cr A s, P(d) = 4.56e-6 N/m^2 (1 AU/d)^2, s the unit\n"
      "vector to the sun; enters Eq. 11 as part of the wrench u = [M; F] in S.")
      .def(py::init([](double area, double cr, py::object cp) {
             const Vec3<double> c = cp.is_none() ? Vec3<double>::Zero() : py_detail::vec3(cp, "cp_offset");
             return srp::Cannonball<double>(py_detail::positive(area, "area"), py_detail::finite(cr, "cr"),
                                            c);
           }),
           py::arg("area"), py::arg("cr") = 1.0, py::arg("cp_offset") = py::none(),
           "area [m^2], cr in [0, 2], cp_offset: centre of pressure from the CoM in S [m] (torque c x F).")
      .def_property_readonly("area", &srp::Cannonball<double>::area)
      .def_property_readonly("cr", &srp::Cannonball<double>::cr)
      .def(
          "wrench",
          [](const srp::Cannonball<double>& c, py::handle R, py::handle s, double d) {
            return batch_wrench(c, R, s, d);
          },
          py::arg("R"), py::arg("sun_dir"), py::arg("distance") = srp::kAU,
          "Wrench [M; F] in S (N m, N). R (..., 3, 3) maps S to N; sun_dir (3,) or (..., 3) in N toward the "
          "sun "
          "(per sample for a time-varying sun); distance to the sun [m].");

  py::class_<srp::Plates<double>>(
      m, "SrpPlates",
      "Flat-plate (faceted) SRP: a facet with normal n, area A, specular/diffuse/absorbed\n"
      "fractions is lit when n.s > 0; F = -P A cos t [(1 - rs) s + 2 (rs cos t + rd/3) n],\n"
      "M = c x F about the CoM (Montenbruck & Gill 3.4). No shadowing.")
      .def(py::init([](py::handle areas, py::handle normals, py::handle centroids, py::handle specular,
                       py::handle diffuse, py::object absorbed) {
             Array A = py_detail::to_array(areas, "areas");
             if (A.ndim() != 1 || A.shape(0) < 1)
               throw py::value_error("argument 'areas' must have shape (F,), got " + py_detail::shape_str(A));
             const py::ssize_t nf = A.shape(0);
             Array Nn = py_detail::to_array(normals, "normals"),
                   C = py_detail::to_array(centroids, "centroids");
             for (auto [arr, name] : {std::pair<Array*, const char*>{&Nn, "normals"}, {&C, "centroids"}}) {
               if (arr->ndim() != 2 || arr->shape(0) != nf || arr->shape(1) != 3)
                 throw py::value_error(std::string("argument '") + name + "' must have shape (" +
                                       std::to_string(nf) + ", 3), got " + py_detail::shape_str(*arr));
               py_detail::require_finite(*arr, name);
             }
             const Eigen::VectorXd s = per_facet(specular, "specular", nf),
                                   d = per_facet(diffuse, "diffuse", nf);
             const Eigen::VectorXd a = absorbed.is_none() ? Eigen::VectorXd(Eigen::VectorXd::Ones(nf) - s - d)
                                                          : per_facet(absorbed, "absorbed", nf);
             std::vector<srp::Facet<double>> f(static_cast<size_t>(nf));
             for (py::ssize_t i = 0; i < nf; ++i) {
               auto& k = f[static_cast<size_t>(i)];
               k.area = A.data()[i];
               k.normal = Eigen::Map<const Vec3<double>>(Nn.data() + 3 * i);
               k.centroid = Eigen::Map<const Vec3<double>>(C.data() + 3 * i);
               k.specular = s(i), k.diffuse = d(i), k.absorbed = a(i);
             }
             try {
               return srp::Plates<double>(std::move(f));
             } catch (const std::invalid_argument& e) {
               throw py::value_error(std::string("SrpPlates: ") + e.what());
             }
           }),
           py::arg("areas"), py::arg("normals"), py::arg("centroids"), py::arg("specular") = 0.0,
           py::arg("diffuse") = 0.0, py::arg("absorbed") = py::none(),
           "areas (F,) [m^2], normals (F, 3) outward in S, centroids (F, 3) from the CoM in S [m], "
           "specular/diffuse/\n"
           "absorbed fractions (numbers or (F,)); absorbed defaults to 1 - specular - diffuse.")
      .def_static(
          "box",
          [](double lx, double ly, double lz, double specular, double diffuse) {
            return srp::box_plates(py_detail::positive(lx, "lx"), py_detail::positive(ly, "ly"),
                                   py_detail::positive(lz, "lz"), specular, diffuse);
          },
          py::arg("lx"), py::arg("ly"), py::arg("lz"), py::arg("specular") = 0.0, py::arg("diffuse") = 0.0,
          "Six facets of a box of sides lx, ly, lz [m] centred on the CoM.")
      .def_property_readonly("num_facets",
                             [](const srp::Plates<double>& p) { return static_cast<int>(p.facets().size()); })
      .def(
          "wrench",
          [](const srp::Plates<double>& p, py::handle R, py::handle s, double d) {
            return batch_wrench(p, R, s, d);
          },
          py::arg("R"), py::arg("sun_dir"), py::arg("distance") = srp::kAU,
          "Wrench [M; F] in S (N m, N) for R (..., 3, 3) (S to N) and sun_dir (3,) or (..., 3) in N.");
}

}  // namespace tse3gnc
