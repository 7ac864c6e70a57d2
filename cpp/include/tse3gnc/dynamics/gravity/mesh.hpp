// Triangle meshes for the polyhedron field: reading OBJ and ASCII PLY, the checks a gravity mesh must pass
// (indices in range, non-degenerate, closed, consistently and outwardly oriented), and an icosphere-based
// ellipsoid mesh. Construction-time code: it allocates, does file I/O and throws std::invalid_argument whose
// message names the file/line or the offending face/edge.
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tse3gnc::gravity {

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;  // 0-based, counter-clockwise seen from outside (outward normal)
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

}  // namespace detail

/// Wavefront OBJ: "v x y z" and "f i j k" lines (1-based, negative = relative, "i/t/n" forms accepted).
inline TriMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open mesh file '" + path + "'");
  TriMesh m;
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("mesh file '" + path + "', line " + std::to_string(lineno) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      Eigen::Vector3d v;
      if (!(ls >> v.x() >> v.y() >> v.z())) fail("expected 'v x y z'");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        long k;
        try {
          size_t used = 0;
          k = std::stol(first, &used);
          if (used != first.size()) throw std::invalid_argument("");
        } catch (...) {
          fail("bad face index '" + tok + "'");
        }
        if (k == 0) fail("face index 0 (OBJ indices start at 1)");
        const long nv = static_cast<long>(m.vertices.size());
        idx.push_back(static_cast<int>(k > 0 ? k - 1 : nv + k));
      }
      if (idx.size() < 3) fail("a face needs at least 3 vertices");
      detail::add_polygon(m, idx);
    }
    // vt, vn, o, g, s, usemtl, mtllib, comments: ignored.
  }
  return m;
}

/// ASCII PLY with "element vertex N" (x y z first among its properties) and "element face M"
/// ("property list ... vertex_indices"); other elements and extra properties are skipped.
inline TriMesh read_ply(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open mesh file '" + path + "'");
  auto fail = [&](const std::string& why) { throw std::invalid_argument("PLY file '" + path + "': " + why); };
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) fail("does not start with 'ply'");
  struct Element {
    std::string name;
    long count = 0;
    std::vector<std::string> props;  // property names ("list" properties keep their name)
    bool has_list = false;
  };
  std::vector<Element> elems;
  bool ascii = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format") {
      std::string f;
      ls >> f;
      ascii = f == "ascii";
      if (!ascii) fail("only 'format ascii 1.0' is supported, got '" + f + "'");
    } else if (w == "element") {
      Element e;
      ls >> e.name >> e.count;
      elems.push_back(e);
    } else if (w == "property") {
      if (elems.empty()) fail("property before any element");
      std::string type, name;
      ls >> type;
      if (type == "list") {
        std::string t1, t2;
        ls >> t1 >> t2;
        elems.back().has_list = true;
      }
      ls >> name;
      elems.back().props.push_back(name);
    } else if (w == "end_header") {
      break;
    }
  }
  if (!ascii) fail("missing 'format ascii 1.0'");
  TriMesh m;
  for (const Element& e : elems) {
    for (long k = 0; k < e.count; ++k) {
      if (!std::getline(in, line)) fail("file ends inside element '" + e.name + "'");
      std::istringstream ls(line);
      if (e.name == "vertex") {
        std::map<std::string, double> vals;
        for (const std::string& p : e.props) {
          double v;
          if (!(ls >> v)) fail("vertex " + std::to_string(k) + ": too few values");
          vals[p] = v;
        }
        if (!vals.count("x") || !vals.count("y") || !vals.count("z")) fail("vertex element without x, y, z");
        m.vertices.emplace_back(vals["x"], vals["y"], vals["z"]);
      } else if (e.name == "face") {
        long n;
        if (!(ls >> n) || n < 3) fail("face " + std::to_string(k) + ": needs a count >= 3 and indices");
        std::vector<int> idx(static_cast<size_t>(n));
        for (auto& i : idx)
          if (!(ls >> i)) fail("face " + std::to_string(k) + ": too few indices");
        detail::add_polygon(m, idx);
      }
    }
  }
  return m;
}

/// Read by extension: .obj or .ply.
inline TriMesh read_mesh(const std::string& path) {
  const std::string ext = detail::lower_ext(path);
  if (ext == "obj") return read_obj(path);
  if (ext == "ply") return read_ply(path);
  throw std::invalid_argument("mesh file '" + path + "': unknown extension (expected .obj or .ply)");
}

/// The checks a gravity mesh must pass; throws std::invalid_argument naming the first failure:
/// at least 4 finite vertices and 4 faces; indices in range and distinct; every face of non-zero area;
/// closed and 2-manifold (each edge shared by exactly two faces); consistently oriented (the two faces
/// traverse a shared edge in opposite directions); outward (positive enclosed volume). Returns the volume.
inline double check_mesh(const std::vector<Eigen::Vector3d>& V, const std::vector<std::array<int, 3>>& F) {
  if (V.size() < 4) throw std::invalid_argument("vertices: a closed mesh needs at least 4 vertices");
  if (F.size() < 4) throw std::invalid_argument("faces: a closed mesh needs at least 4 faces");
  double scale = 0;
  for (size_t i = 0; i < V.size(); ++i) {
    if (!V[i].allFinite())
      throw std::invalid_argument("vertices: vertex " + std::to_string(i) + " is not finite");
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
        throw std::invalid_argument("faces: face " + std::to_string(f) + " has vertex index " +
                                    std::to_string(t[k]) + " outside [0, " + std::to_string(nv - 1) + "]");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw std::invalid_argument("faces: face " + std::to_string(f) + " repeats a vertex (degenerate)");
    const Eigen::Vector3d n = (V[t[1]] - V[t[0]]).cross(V[t[2]] - V[t[0]]);
    if (!(n.norm() > 1e-12 * scale * scale))
      throw std::invalid_argument("faces: face " + std::to_string(f) + " has zero area (degenerate)");
    vol6 += V[t[0]].dot(V[t[1]].cross(V[t[2]]));
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      if (++directed[key(i, j)] > 1)
        throw std::invalid_argument(
            "faces: edge (" + std::to_string(i) + ", " + std::to_string(j) +
            ") is traversed in the same direction by two faces (inconsistent orientation "
            "or non-manifold edge; face " +
            std::to_string(f) + ")");
    }
  }
  for (const auto& kv : directed) {
    const int i = static_cast<int>(kv.first >> 32), j = static_cast<int>(kv.first & 0xffffffffu);
    if (!directed.count(key(j, i)))
      throw std::invalid_argument("faces: mesh is not closed (edge (" + std::to_string(i) + ", " +
                                  std::to_string(j) +
                                  ") belongs to one face only, or its neighbour is oppositely oriented)");
  }
  const double vol = vol6 / 6.0;
  if (!(vol > 0))
    throw std::invalid_argument(
        "faces: the enclosed volume is negative (faces oriented inward); reverse the vertex order of every "
        "face");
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
