// Triangle meshes for the polyhedron field: reading OBJ and ASCII PLY, the checks a gravity mesh must pass
// (indices in range, non-degenerate, closed, consistently and outwardly oriented), and an icosphere-based
// ellipsoid mesh. Construction-time code: it allocates and does file I/O. Two paths: the error-code one
// (parse_obj_text, parse_ply_text, try_read_mesh -> MeshResult; mesh_error -> message), which never throws
// and serves -fno-exceptions builds and the fuzzers (tests/fuzz), and the throwing convenience API on top
// (read_obj, read_ply, read_mesh, check_mesh: std::invalid_argument with the same message). Messages name
// the file and line, or the offending vertex/face/edge.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tse3gnc/invalid_argument.hpp"
#include "tse3gnc/io/text.hpp"

namespace tse3gnc::gravity {

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;  // 0-based, counter-clockwise seen from outside (outward normal)
};

/// A parsed mesh or the reason there is none (error empty on success).
struct MeshResult {
  TriMesh mesh;
  std::string error;
  explicit operator bool() const noexcept { return error.empty(); }
};

namespace detail {

inline std::string lower_ext(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Polygons with more than three corners are split into a fan (fine for the convex faces mesh tools write).
inline void add_polygon(TriMesh& m, const std::vector<int>& idx) {
  for (size_t k = 1; k + 1 < idx.size(); ++k) m.faces.push_back({idx[0], idx[k], idx[k + 1]});
}

inline MeshResult mesh_failure(std::string why) {
  MeshResult r;
  r.error = std::move(why);
  return r;
}

}  // namespace detail

/// Wavefront OBJ text: "v x y z" (extra columns such as w or colours ignored) and "f i j k ..." lines
/// (1-based, negative = relative to the last vertex, "i/t/n" forms accepted; a face may only use vertices
/// defined above it). Other statements (vt, vn, o, g, s, usemtl, mtllib, comments) are ignored.
inline MeshResult parse_obj_text(std::string_view text, const std::string& name = "OBJ text") {
  MeshResult r;
  TriMesh& m = r.mesh;
  io::Lines lines(text);
  std::string_view line, tok;
  std::vector<int> idx;
  auto fail = [&](const std::string& why) {
    return detail::mesh_failure("mesh file '" + name + "', line " + std::to_string(lines.number()) + ": " +
                                why);
  };
  while (lines.next(line)) {
    io::Tokens ts(line);
    if (!ts.next(tok)) continue;
    if (tok == "v") {
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) {
        if (!ts.next(tok)) return fail("expected 'v x y z'");
        if (!io::parse_finite(tok, v(k)))
          return fail("vertex coordinate " + io::quote(tok) + " is not a finite number");
      }
      if (m.vertices.size() >= static_cast<size_t>(INT_MAX)) return fail("more than 2^31 - 1 vertices");
      m.vertices.push_back(v);
    } else if (tok == "f") {
      idx.clear();
      const long long nv = static_cast<long long>(m.vertices.size());
      while (ts.next(tok)) {
        const std::string_view first = tok.substr(0, tok.find('/'));
        long long k = 0;
        if (!io::parse_int(first, -static_cast<long long>(INT_MAX), INT_MAX, k))
          return fail("bad face index " + io::quote(tok));
        if (k == 0) return fail("face index 0 (OBJ indices start at 1)");
        const long long i = k > 0 ? k - 1 : nv + k;
        if (i < 0 || i >= nv)
          return fail("face index " + std::to_string(k) + " refers to no vertex defined above it (" +
                      std::to_string(nv) + " so far)");
        idx.push_back(static_cast<int>(i));
      }
      if (idx.size() < 3) return fail("a face needs at least 3 vertices");
      detail::add_polygon(m, idx);
    }
  }
  return r;
}

/// ASCII PLY text: "element vertex N" (scalar properties x, y, z among others) and "element face M" (a list
/// property vertex_indices or vertex_index among others); other elements and properties are skipped. Each
/// element item is one line holding exactly its properties' values; counts are checked against the data,
/// never trusted for allocation.
inline MeshResult parse_ply_text(std::string_view text, const std::string& name = "PLY text") {
  io::Lines lines(text);
  std::string_view line, tok;
  auto fail = [&](const std::string& why) {
    return detail::mesh_failure("PLY file '" + name + "', line " + std::to_string(lines.number()) + ": " +
                                why);
  };
  struct Property {
    std::string name;
    bool list = false;
  };
  struct Element {
    std::string name;
    long long count = 0;
    std::vector<Property> props;
  };
  auto is_type = [](std::string_view t) {
    static constexpr std::string_view kTypes[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                                  "float", "double", "int8",    "uint8",  "int16", "uint16",
                                                  "int32", "uint32", "float32", "float64"};
    return std::find(std::begin(kTypes), std::end(kTypes), t) != std::end(kTypes);
  };
  if (!lines.next(line)) return fail("empty file (expected 'ply')");
  {
    io::Tokens ts(line);
    if (!ts.next(tok) || tok != "ply" || ts.next(tok)) return fail("does not start with 'ply'");
  }
  std::vector<Element> elems;
  bool ascii = false, ended = false;
  while (!ended && lines.next(line)) {
    io::Tokens ts(line);
    if (!ts.next(tok)) continue;
    if (tok == "format") {
      if (!ts.next(tok)) return fail("'format' without a value");
      if (tok != "ascii") return fail("only 'format ascii 1.0' is supported, got " + io::quote(tok));
      ascii = true;
    } else if (tok == "element") {
      Element e;
      std::string_view cnt;
      if (!ts.next(tok) || !ts.next(cnt)) return fail("expected 'element <name> <count>'");
      e.name = std::string(tok);
      if (!io::parse_int(cnt, 0, INT_MAX, e.count))
        return fail("element '" + e.name + "': count " + io::quote(cnt) +
                    " is not an integer in [0, 2^31 - 1]");
      for (const Element& o : elems)
        if (o.name == e.name) return fail("element '" + e.name + "' declared twice");
      elems.push_back(std::move(e));
    } else if (tok == "property") {
      if (elems.empty()) return fail("property before any element");
      Property p;
      if (!ts.next(tok)) return fail("'property' without a type");
      if (tok == "list") {
        std::string_view t1, t2;
        if (!ts.next(t1) || !ts.next(t2) || !is_type(t1) || !is_type(t2))
          return fail("expected 'property list <count type> <item type> <name>'");
        p.list = true;
      } else if (!is_type(tok)) {
        return fail("unknown property type " + io::quote(tok));
      }
      if (!ts.next(tok)) return fail("property without a name");
      p.name = std::string(tok);
      elems.back().props.push_back(std::move(p));
    } else if (tok == "end_header") {
      ended = true;
    } else if (tok != "comment" && tok != "obj_info") {
      return fail("unknown header line " + io::quote(tok));
    }
  }
  if (!ended) return fail("the header has no 'end_header'");
  if (!ascii) return fail("missing 'format ascii 1.0'");
  MeshResult r;
  TriMesh& m = r.mesh;
  bool have_vertices = false;
  std::vector<int> idx;
  for (const Element& e : elems) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iv = -1;
    for (int k = 0; k < static_cast<int>(e.props.size()); ++k) {
      const Property& p = e.props[static_cast<size_t>(k)];
      if (is_vertex && !p.list) {
        if (p.name == "x") ix = k;
        if (p.name == "y") iy = k;
        if (p.name == "z") iz = k;
      }
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) iv = k;
    }
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) return fail("element 'vertex' needs properties x, y, z");
    if (is_face && iv < 0) return fail("element 'face' needs a list property 'vertex_indices'");
    if (is_face && !have_vertices) return fail("element 'face' comes before element 'vertex'");
    const long long nv = static_cast<long long>(m.vertices.size());
    for (long long item = 0; item < e.count; ++item) {
      const std::string id =
          "element '" + e.name + "' item " + std::to_string(item) + " of " + std::to_string(e.count);
      if (!lines.next(line)) return fail("file ends inside " + id);
      io::Tokens ts(line);
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      idx.clear();
      for (int k = 0; k < static_cast<int>(e.props.size()); ++k) {
        const Property& p = e.props[static_cast<size_t>(k)];
        if (!ts.next(tok)) return fail(id + ": too few values for the header's properties");
        if (!p.list) {
          double x;
          if (!io::parse_finite(tok, x))
            return fail(id + ": property '" + p.name + "' value " + io::quote(tok) +
                        " is not a finite number");
          if (k == ix) v.x() = x;
          if (k == iy) v.y() = x;
          if (k == iz) v.z() = x;
          continue;
        }
        long long n = 0;
        if (!io::parse_int(tok, 0, INT_MAX, n))
          return fail(id + ": list '" + p.name + "' count " + io::quote(tok) +
                      " is not a non-negative integer");
        for (long long j = 0; j < n; ++j) {
          if (!ts.next(tok))
            return fail(id + ": list '" + p.name + "' has fewer than its " + std::to_string(n) + " values");
          if (k != iv) continue;
          long long i = 0;
          if (!io::parse_int(tok, LLONG_MIN, LLONG_MAX, i) || i < 0 || i >= nv)
            return fail(id + ": vertex index " + io::quote(tok) + " outside [0, " + std::to_string(nv - 1) +
                        "]");
          idx.push_back(static_cast<int>(i));
        }
        if (k == iv && n < 3) return fail(id + ": a face needs at least 3 vertex indices");
      }
      if (ts.next(tok)) return fail(id + ": more values than the header's properties");
      if (is_vertex) m.vertices.push_back(v);
      if (is_face) detail::add_polygon(m, idx);
    }
    if (is_vertex) have_vertices = true;
  }
  while (lines.next(line)) {
    io::Tokens ts(line);
    if (ts.next(tok)) return fail("data after the last element");
  }
  return r;
}

/// Read a mesh file by extension (.obj or .ply) through the error-code path.
inline MeshResult try_read_mesh(const std::string& path) {
  const std::string ext = detail::lower_ext(path);
  if (ext != "obj" && ext != "ply")
    return detail::mesh_failure("mesh file '" + path + "': unknown extension (expected .obj or .ply)");
  std::string text;
  const std::string err = io::read_file(path, text);
  if (!err.empty()) return detail::mesh_failure("cannot open mesh file '" + path + "'");
  return ext == "obj" ? parse_obj_text(text, path) : parse_ply_text(text, path);
}

/// The checks a gravity mesh must pass; returns the first failure (empty: the mesh passes, and *volume, if
/// given, receives its enclosed volume): at least 4 finite vertices and 4 faces; coordinates below 1e100 in
/// magnitude (so that areas and volumes stay finite); indices in range and distinct; every face of non-zero
/// area; closed and 2-manifold (each edge shared by exactly two faces); consistently oriented (the two faces
/// traverse a shared edge in opposite directions); outward (positive enclosed volume).
inline std::string mesh_error(const std::vector<Eigen::Vector3d>& V, const std::vector<std::array<int, 3>>& F,
                              double* volume = nullptr) {
  if (V.size() < 4) return "vertices: a closed mesh needs at least 4 vertices";
  if (F.size() < 4) return "faces: a closed mesh needs at least 4 faces";
  if (V.size() > static_cast<size_t>(INT_MAX)) return "vertices: more than 2^31 - 1 vertices";
  double scale = 0;
  for (size_t i = 0; i < V.size(); ++i) {
    if (!V[i].allFinite()) return "vertices: vertex " + std::to_string(i) + " is not finite";
    if (!(V[i].cwiseAbs().maxCoeff() < 1e100))
      return "vertices: vertex " + std::to_string(i) + " has a coordinate of magnitude >= 1e100";
    scale = std::max(scale, V[i].cwiseAbs().maxCoeff());
  }
  const long nv = static_cast<long>(V.size());
  std::unordered_map<std::uint64_t, int> directed;  // (i, j) -> count
  directed.reserve(F.size() * 3);
  auto key = [](int i, int j) {
    return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j);
  };
  double vol6 = 0;
  for (size_t f = 0; f < F.size(); ++f) {
    const auto& t = F[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        return "faces: face " + std::to_string(f) + " has vertex index " + std::to_string(t[k]) +
               " outside [0, " + std::to_string(nv - 1) + "]";
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      return "faces: face " + std::to_string(f) + " repeats a vertex (degenerate)";
    const Eigen::Vector3d n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
    if (!(n.norm() > 1e-12 * scale * scale))
      return "faces: face " + std::to_string(f) + " has zero area (degenerate)";
    vol6 += V[t[0]].dot(V[t[1]].cross(V[t[2]]));
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      if (++directed[key(i, j)] > 1)
        return "faces: edge (" + std::to_string(i) + ", " + std::to_string(j) +
               ") is traversed in the same direction by two faces (inconsistent orientation or non-manifold "
               "edge; face " +
               std::to_string(f) + ")";
    }
  }
  for (const auto& kv : directed) {
    const int i = static_cast<int>(kv.first >> 32), j = static_cast<int>(kv.first & 0xffffffffu);
    if (!directed.count(key(j, i)))
      return "faces: mesh is not closed (edge (" + std::to_string(i) + ", " + std::to_string(j) +
             ") belongs to one face only, or its neighbour is oppositely oriented)";
  }
  const double vol = vol6 / 6.0;
  if (!(vol > 0))
    return "faces: the enclosed volume is negative (faces oriented inward); reverse the vertex order of "
           "every "
           "face";
  if (!(vol > 1e-12 * scale * scale * scale))
    return "faces: the enclosed volume is zero to round-off (a flat or self-cancelling mesh)";
  if (volume) *volume = vol;
  return {};
}

// ---- The throwing convenience API (std::invalid_argument with the messages above). ----

/// Wavefront OBJ file (see parse_obj_text).
inline TriMesh read_obj(const std::string& path) {
  std::string text;
  if (!io::read_file(path, text).empty()) raise_invalid_argument("cannot open mesh file '" + path + "'");
  MeshResult r = parse_obj_text(text, path);
  if (!r) raise_invalid_argument(r.error);
  return std::move(r.mesh);
}

/// ASCII PLY file (see parse_ply_text).
inline TriMesh read_ply(const std::string& path) {
  std::string text;
  if (!io::read_file(path, text).empty()) raise_invalid_argument("cannot open mesh file '" + path + "'");
  MeshResult r = parse_ply_text(text, path);
  if (!r) raise_invalid_argument(r.error);
  return std::move(r.mesh);
}

/// Read by extension: .obj or .ply.
inline TriMesh read_mesh(const std::string& path) {
  MeshResult r = try_read_mesh(path);
  if (!r) raise_invalid_argument(r.error);
  return std::move(r.mesh);
}

/// mesh_error as an exception; returns the enclosed volume.
inline double check_mesh(const std::vector<Eigen::Vector3d>& V, const std::vector<std::array<int, 3>>& F) {
  double vol = 0;
  const std::string err = mesh_error(V, F, &vol);
  if (!err.empty()) raise_invalid_argument(err);
  return vol;
}

/// An icosphere subdivided `level` times (20 * 4^level faces), its vertices on the unit sphere mapped to the
/// ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (all vertices on the surface, outward orientation).
inline TriMesh ellipsoid_mesh(double a, double b, double c, int level) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0},
                                    {0, -1, p}, {0, 1, p}, {0, -1, -p}, {0, 1, -p},
                                    {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  for (auto& x : v) x.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int i, int j) {
      const auto k = std::make_pair(std::min(i, j), std::max(i, j));
      const auto it = mid.find(k);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<size_t>(i)] + v[static_cast<size_t>(j)]).normalized());
      return mid[k] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    g.reserve(f.size() * 4);
    for (const auto& t : f) {
      const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      g.push_back({t[0], ab, ca});
      g.push_back({t[1], bc, ab});
      g.push_back({t[2], ca, bc});
      g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  for (auto& x : v) x = Eigen::Vector3d(a * x.x(), b * x.y(), c * x.z());
  return TriMesh{v, f};
}

}  // namespace tse3gnc::gravity
