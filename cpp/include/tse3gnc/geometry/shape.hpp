// The small body's shape for line-of-sight queries (camera occlusion, laser altimetry): a triangle mesh in
// the body-fixed frame B with a bounding-volume hierarchy (BVH) over its faces. The mesh comes from the same
// OBJ/PLY reader and the same checks as the polyhedron gravity (dynamics/gravity/mesh.hpp: closed, outward,
// non-degenerate), or is an icosphere tessellation of the ellipsoid when a scenario has no mesh.
//
// BVH: axis-aligned boxes, binned surface-area-heuristic splits (16 bins on the longest centroid axis),
// leaves of at most 4 triangles, nodes in depth-first order (the left child follows its parent). Below depth
// kMaxSahDepth splits are at the median, so the depth stays below kStackSize for any mesh of < 2^28 faces.
// Construction allocates (setup time, throws std::invalid_argument naming the field); the queries are
// noexcept, allocation-free and use a fixed-size traversal stack.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/geometry/ray_triangle.hpp"
#include "tse3gnc/invalid_argument.hpp"

namespace tse3gnc::geometry {

/// The first intersection of a ray: t (in units of |d|) and the mesh face hit (-1: none).
template <class S>
struct RayHit {
  S t = S(-1);
  int face = -1;
  S u = S(0), v = S(0);  ///< barycentric coordinates of the hit (weights of the face's 2nd and 3rd vertex)
  bool hit() const noexcept { return face >= 0; }
};

template <class S>
class Shape {
 public:
  static constexpr int kLeafSize = 4;
  static constexpr int kStackSize = 128;
  static constexpr int kMaxSahDepth = 96;

  /// Checks the mesh (gravity::check_mesh: the one mesh check) and builds the BVH.
  explicit Shape(const gravity::TriMesh& mesh) : mesh_(mesh) {
    if (mesh.faces.empty()) raise_invalid_argument("mesh: no faces (empty mesh)");
    gravity::check_mesh(mesh.vertices, mesh.faces);
    build();
  }
  static Shape from_file(const std::string& path) {
    const gravity::TriMesh m = gravity::read_mesh(path);
    if (m.faces.empty()) raise_invalid_argument("mesh file '" + path + "': no faces (empty mesh)");
    return Shape(m);
  }
  /// The ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 as an icosphere of 20 * 4^level faces (vertices on the
  /// surface; level 4: 5120 faces, chord sag ~ 1e-3 of the radius).
  static Shape ellipsoid(S a, S b, S c, int level = 4) {
    auto positive = [](S x, const char* name) {
      if (!(std::isfinite(static_cast<double>(x)) && x > S(0)))
        raise_invalid_argument(std::string(name) + " must be a finite number > 0");
    };
    positive(a, "semi-axis a"), positive(b, "semi-axis b"), positive(c, "semi-axis c");
    if (level < 0 || level > 8) raise_invalid_argument("level must be in [0, 8]");
    return Shape(gravity::ellipsoid_mesh(static_cast<double>(a), static_cast<double>(b),
                                         static_cast<double>(c), level));
  }

  const gravity::TriMesh& mesh() const noexcept { return mesh_; }
  int face_count() const noexcept { return static_cast<int>(mesh_.faces.size()); }
  int node_count() const noexcept { return static_cast<int>(nodes_.size()); }
  int depth() const noexcept { return depth_; }
  /// Outward unit normal, centroid and area of mesh face f.
  const Vec3<S>& normal(int f) const noexcept { return normal_[static_cast<size_t>(f)]; }
  Vec3<S> vertex(int f, int k) const noexcept {
    return mesh_.vertices[static_cast<size_t>(mesh_.faces[static_cast<size_t>(f)][static_cast<size_t>(k)])]
        .template cast<S>();
  }
  Vec3<S> centroid(int f) const noexcept { return (vertex(f, 0) + vertex(f, 1) + vertex(f, 2)) / S(3); }
  S area(int f) const noexcept {
    return S(0.5) * (vertex(f, 1) - vertex(f, 0)).cross(vertex(f, 2) - vertex(f, 0)).norm();
  }
  /// The largest vertex distance from the origin (B's origin, the centre of mass).
  S bounding_radius() const noexcept { return radius_; }

  /// The nearest hit of o + t d, t in [t_min, t_max] (d need not be unit; t is in units of |d|).
  RayHit<S> first_hit(const Vec3<S>& o, const Vec3<S>& d, S t_min = S(0),
                      S t_max = std::numeric_limits<S>::infinity()) const noexcept {
    RayHit<S> best;
    if (!(o.allFinite() && d.allFinite()) || d.isZero(S(0))) return best;
    const Arr inv = inverse_dir(d);
    S t_best = t_max;
    std::array<int, kStackSize> stack;
    int top = 0;
    int node = 0;
    if (!(box_entry(nodes_[0], o, inv, t_min, t_best) <= t_best)) return best;
    for (;;) {
      const Node& n = nodes_[static_cast<size_t>(node)];
      if (n.count > 0) {
        for (int k = n.index; k < n.index + n.count; ++k) {
          const Tri& tr = tris_[static_cast<size_t>(k)];
          S u, v;
          const S t = ray_triangle<S>(o, d, tr.v0, tr.e1, tr.e2, t_min, t_best, &u, &v);
          if (t >= S(0)) {
            t_best = t;
            best.t = t, best.u = u, best.v = v, best.face = face_[static_cast<size_t>(k)];
          }
        }
      } else {
        const int l = node + 1, r = n.index;
        const S tl = box_entry(nodes_[static_cast<size_t>(l)], o, inv, t_min, t_best);
        const S tr = box_entry(nodes_[static_cast<size_t>(r)], o, inv, t_min, t_best);
        const bool hl = tl <= t_best, hr = tr <= t_best;
        if (hl && hr) {
          const bool left_first = tl <= tr;
          stack[static_cast<size_t>(top++)] = left_first ? r : l;
          node = left_first ? l : r;
          continue;
        }
        if (hl || hr) {
          node = hl ? l : r;
          continue;
        }
      }
      // Pop, skipping boxes that now start beyond the best hit.
      bool found = false;
      while (top > 0) {
        node = stack[static_cast<size_t>(--top)];
        if (box_entry(nodes_[static_cast<size_t>(node)], o, inv, t_min, t_best) <= t_best) {
          found = true;
          break;
        }
      }
      if (!found) return best;
    }
  }

  /// Whether o + t d meets the surface for some t in [t_min, t_max] (stops at the first hit found).
  bool any_hit(const Vec3<S>& o, const Vec3<S>& d, S t_min, S t_max) const noexcept {
    if (!(o.allFinite() && d.allFinite()) || d.isZero(S(0))) return false;
    const Arr inv = inverse_dir(d);
    std::array<int, kStackSize> stack;
    int top = 0;
    stack[static_cast<size_t>(top++)] = 0;
    while (top > 0) {
      const int node = stack[static_cast<size_t>(--top)];
      const Node& n = nodes_[static_cast<size_t>(node)];
      if (!(box_entry(n, o, inv, t_min, t_max) <= t_max)) continue;
      if (n.count > 0) {
        for (int k = n.index; k < n.index + n.count; ++k) {
          const Tri& tr = tris_[static_cast<size_t>(k)];
          if (ray_triangle<S>(o, d, tr.v0, tr.e1, tr.e2, t_min, t_max) >= S(0)) return true;
        }
      } else {
        stack[static_cast<size_t>(top++)] = n.index;
        stack[static_cast<size_t>(top++)] = node + 1;
      }
    }
    return false;
  }

 private:
  using Arr = Eigen::Array<S, 3, 1>;
  struct Node {
    Arr lo, hi;
    int index = 0;  ///< leaf: first triangle; inner node: the right child (the left one is this + 1)
    int count = 0;  ///< leaf: number of triangles (> 0); inner node: 0
  };
  struct Tri {
    Vec3<S> v0, e1, e2;
  };
  struct Item {
    Arr lo, hi, c;
    int face;
  };

  static Arr inverse_dir(const Vec3<S>& d) noexcept {
    Arr inv;
    for (int i = 0; i < 3; ++i) {
      const S di = std::abs(d(i)) < S(1e-300) ? std::copysign(S(1e-300), d(i)) : d(i);
      inv(i) = S(1) / di;
    }
    return inv;
  }
  /// The entry parameter of the ray into the box clipped to [t_min, t_max], or +inf when it misses.
  static S box_entry(const Node& n, const Vec3<S>& o, const Arr& inv, S t_min, S t_max) noexcept {
    const Arr a = (n.lo - o.array()) * inv, b = (n.hi - o.array()) * inv;
    const S t0 = std::max(a.min(b).maxCoeff(), t_min), t1 = std::min(a.max(b).minCoeff(), t_max);
    return t0 <= t1 ? t0 : std::numeric_limits<S>::infinity();
  }

  void build() {
    const size_t nf = mesh_.faces.size();
    normal_.resize(nf);
    std::vector<Item> items(nf);
    radius_ = S(0);
    for (const auto& p : mesh_.vertices) radius_ = std::max(radius_, S(p.norm()));
    for (size_t f = 0; f < nf; ++f) {
      const int i = static_cast<int>(f);
      const Vec3<S> a = vertex(i, 0), b = vertex(i, 1), c = vertex(i, 2);
      normal_[f] = (b - a).cross(c - a).normalized();
      items[f].lo = a.array().min(b.array()).min(c.array());
      items[f].hi = a.array().max(b.array()).max(c.array());
      items[f].c = (a + b + c).array() / S(3);
      items[f].face = i;
    }
    nodes_.clear();
    nodes_.reserve(2 * nf / kLeafSize + 1);
    tris_.clear();
    tris_.reserve(nf);
    face_.clear();
    face_.reserve(nf);
    depth_ = 0;
    build_node(items, 0, nf, 1);
  }

  static S half_area(const Arr& lo, const Arr& hi) noexcept {
    const Arr e = (hi - lo).max(S(0));
    return e(0) * e(1) + e(1) * e(2) + e(2) * e(0);
  }

  int build_node(std::vector<Item>& it, size_t begin, size_t end, int depth) {
    depth_ = std::max(depth_, depth);
    const int id = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Arr lo = Arr::Constant(std::numeric_limits<S>::infinity()), hi = -lo;
    Arr clo = lo, chi = hi;
    for (size_t k = begin; k < end; ++k) {
      lo = lo.min(it[k].lo), hi = hi.max(it[k].hi);
      clo = clo.min(it[k].c), chi = chi.max(it[k].c);
    }
    nodes_[static_cast<size_t>(id)].lo = lo;
    nodes_[static_cast<size_t>(id)].hi = hi;
    const size_t n = end - begin;
    int axis;
    const S extent = (chi - clo).maxCoeff(&axis);
    if (n <= static_cast<size_t>(kLeafSize) || !(extent > S(0))) {
      make_leaf(it, begin, end, id);
      return id;
    }
    size_t mid = begin + n / 2;
    bool sah_ok = false;
    if (depth < kMaxSahDepth) {
      constexpr int kBins = 16;
      std::array<Arr, kBins> blo, bhi;
      std::array<size_t, kBins> bn{};
      blo.fill(Arr::Constant(std::numeric_limits<S>::infinity()));
      bhi.fill(Arr::Constant(-std::numeric_limits<S>::infinity()));
      auto bin_of = [&](const Item& x) {
        const int b = static_cast<int>(S(kBins) * (x.c(axis) - clo(axis)) / extent);
        return std::clamp(b, 0, kBins - 1);
      };
      for (size_t k = begin; k < end; ++k) {
        const int b = bin_of(it[k]);
        ++bn[static_cast<size_t>(b)];
        blo[static_cast<size_t>(b)] = blo[static_cast<size_t>(b)].min(it[k].lo);
        bhi[static_cast<size_t>(b)] = bhi[static_cast<size_t>(b)].max(it[k].hi);
      }
      // Sweep: cost(split after bin s) = A_left N_left + A_right N_right.
      std::array<S, kBins> right_cost{};
      Arr rlo = Arr::Constant(std::numeric_limits<S>::infinity()), rhi = -rlo;
      size_t rn = 0;
      for (int b = kBins - 1; b > 0; --b) {
        rlo = rlo.min(blo[static_cast<size_t>(b)]), rhi = rhi.max(bhi[static_cast<size_t>(b)]);
        rn += bn[static_cast<size_t>(b)];
        right_cost[static_cast<size_t>(b)] = rn ? half_area(rlo, rhi) * S(rn) : S(0);
      }
      Arr llo = Arr::Constant(std::numeric_limits<S>::infinity()), lhi = -llo;
      size_t ln = 0;
      S best = std::numeric_limits<S>::infinity();
      int best_split = -1;
      for (int s = 0; s < kBins - 1; ++s) {
        llo = llo.min(blo[static_cast<size_t>(s)]), lhi = lhi.max(bhi[static_cast<size_t>(s)]);
        ln += bn[static_cast<size_t>(s)];
        if (ln == 0 || ln == n) continue;
        const S cost = half_area(llo, lhi) * S(ln) + right_cost[static_cast<size_t>(s + 1)];
        if (cost < best) best = cost, best_split = s;
      }
      if (best_split >= 0) {
        const auto p =
            std::partition(it.begin() + static_cast<long>(begin), it.begin() + static_cast<long>(end),
                           [&](const Item& x) { return bin_of(x) <= best_split; });
        mid = static_cast<size_t>(p - it.begin());
        sah_ok = mid > begin && mid < end;
      }
    }
    if (!sah_ok) {
      mid = begin + n / 2;
      std::nth_element(it.begin() + static_cast<long>(begin), it.begin() + static_cast<long>(mid),
                       it.begin() + static_cast<long>(end),
                       [axis](const Item& x, const Item& y) { return x.c(axis) < y.c(axis); });
    }
    build_node(it, begin, mid, depth + 1);
    const int right = build_node(it, mid, end, depth + 1);
    nodes_[static_cast<size_t>(id)].index = right;
    nodes_[static_cast<size_t>(id)].count = 0;
    return id;
  }

  void make_leaf(const std::vector<Item>& it, size_t begin, size_t end, int id) {
    nodes_[static_cast<size_t>(id)].index = static_cast<int>(tris_.size());
    nodes_[static_cast<size_t>(id)].count = static_cast<int>(end - begin);
    for (size_t k = begin; k < end; ++k) {
      const int f = it[k].face;
      const Vec3<S> a = vertex(f, 0);
      tris_.push_back(Tri{a, vertex(f, 1) - a, vertex(f, 2) - a});
      face_.push_back(f);
    }
  }

  gravity::TriMesh mesh_;
  std::vector<Node> nodes_;
  std::vector<Tri> tris_;  // in BVH leaf order
  std::vector<int> face_;  // BVH leaf order -> mesh face
  std::vector<Vec3<S>> normal_;
  S radius_ = S(0);
  int depth_ = 0;
};

}  // namespace tse3gnc::geometry
