// The exact field of a homogeneous polyhedron (Werner & Scheeres 1997, Celest. Mech. 65, 313):
//   U = G rho/2 sum_e r_e.E_e.r_e L_e - G rho/2 sum_f r_f.F_f.r_f omega_f
//   a = -G rho sum_e E_e r_e L_e + G rho sum_f F_f r_f omega_f,   H = G rho sum_e E_e L_e - G rho sum_f F_f
//   omega_f Laplacian = -G rho sum_f omega_f (0 outside, -4 pi G rho inside),
// with r_e, r_f from the field point to a vertex of the edge/face, E_e = n_A n_A,e^T + n_B n_B,e^T the edge
// dyad (face normals times the outward in-plane edge normals of the two faces), F_f = n_f n_f^T,
// L_e = ln((r_i + r_j + e)/(r_i + r_j - e)) and omega_f the signed solid angle of face f
// (van Oosterom & Strackee: 2 atan2(r1.(r2 x r3), r1 r2 r3 + r1 (r2.r3) + r2 (r3.r1) + r3 (r1.r2))).
//
// Speed: the dyads are precomputed, and edges and faces are stored as structure-of-arrays blocks that carry
// their own vertex coordinates, so evaluate() streams through memory with no gather, no allocation and
// fixed-size Eigen array blocks that vectorize (including log; atan2 is a branch-free polynomial here).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "tse3gnc/dynamics/gravity/field.hpp"
#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/invalid_argument.hpp"

// GCC 12 flags Eigen's AVX-512 reductions and sqrt (built on _mm512_undefined_pd) as uninitialized under
// -march=native: a known false positive, silenced for this header only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace tse3gnc::gravity {

namespace detail {

/// atan2 on arrays, branch-free (vectorizes): reduce to t = min/max in [0, 1], then to |u| <= tan(pi/16)
/// around 0, tan(pi/8) or 1, then an odd Taylor series to z^10 (truncation < 1e-17).
template <class A>
inline A atan2_array(const A& y, const A& x) {
  using S = typename A::Scalar;
  const S pi = S(3.14159265358979323846);
  const A ax = x.abs(), ay = y.abs();
  const A mx = ax.max(ay), mn = ax.min(ay);
  // t = mn/mx in [0, 1] and u = (t - c)/(1 + t c) = (mn - c mx)/(mx + c mn): one division per element.
  const A safe_mx = (mx > S(0)).select(mx, A::Ones());
  const S t8 = S(0.41421356237309504880);                // tan(pi/8)
  const auto hi = mn > S(0.66817863791929891999) * mx;   // t > tan(3 pi/16)
  const auto mid = mn > S(0.19891236737965800691) * mx;  // t > tan(pi/16)
  const A c = hi.select(A::Ones(), mid.select(A::Constant(t8), A::Zero()));
  const A base = hi.select(A::Constant(pi / 4), mid.select(A::Constant(pi / 8), A::Zero()));
  const A u = (mn - c * mx) / (safe_mx + c * mn);
  const A z = u * u;
  A p = A::Constant(S(1) / 21);
  for (int k = 9; k >= 0; --k) p = S(1) / S(2 * k + 1) - z * p;
  A r = base + u * p;
  r = (ay > ax).select(pi / 2 - r, r);
  r = (x < S(0)).select(pi - r, r);
  return (y < S(0)).select(-r, r);
}

}  // namespace detail

template <class S>
class Polyhedron : public FieldBase<Polyhedron<S>, S> {
 public:
  static constexpr int B = 16;  // block length of the structure-of-arrays loops
  using Block = Eigen::Array<S, B, 1>;
  static constexpr double G_SI = 6.67430e-11;  // CODATA 2018 [m^3 kg^-1 s^-2]

  /// Field of the mesh with total GM = mu (density mu/(G volume)).
  static Polyhedron from_mu(const TriMesh& mesh, S mu) {
    if (!(std::isfinite(static_cast<double>(mu)) && mu > S(0)))
      raise_invalid_argument("mu must be a finite number > 0");
    Polyhedron p(mesh);
    p.G_rho_ = mu / S(p.volume_);
    return p;
  }
  /// Field of the mesh with density rho [kg/m^3] (G in SI unless given).
  static Polyhedron from_density(const TriMesh& mesh, S density, S G = S(G_SI)) {
    if (!(std::isfinite(static_cast<double>(density)) && density > S(0)))
      raise_invalid_argument("density must be a finite number > 0");
    if (!(std::isfinite(static_cast<double>(G)) && G > S(0)))
      raise_invalid_argument("G must be a finite number > 0");
    Polyhedron p(mesh);
    p.G_rho_ = G * density;
    return p;
  }

  S mu() const noexcept { return G_rho_ * S(volume_); }
  S G_rho() const noexcept { return G_rho_; }
  S volume() const noexcept { return S(volume_); }
  /// Centre of mass of the homogeneous body (the frame B origin should sit there).
  const Eigen::Vector3d& center_of_mass() const noexcept { return com_; }
  int num_vertices() const noexcept { return nv_; }
  int num_faces() const noexcept { return nf_; }
  int num_edges() const noexcept { return ne_; }
  bool valid() const noexcept { return nf_ > 0 && std::isfinite(G_rho_) && G_rho_ > S(0); }

  /// Sum of the faces' signed solid angles: 4 pi inside, 0 outside, 2 pi on a face.
  S solid_angle_sum(const Vec3<S>& x) const noexcept {
    Block acc = Block::Zero();
    for (size_t b = 0; b < d_->fx[0].size() / B; ++b) acc += omega_block(x, b);
    return acc.sum();
  }
  /// Laplacian of U (Poisson): -G rho sum omega_f.
  S laplacian(const Vec3<S>& x) const noexcept { return -G_rho_ * solid_angle_sum(x); }
  bool inside(const Vec3<S>& x_B) const noexcept {
    return solid_angle_sum(x_B) > S(2 * 3.14159265358979323846);
  }

  void evaluate(const Vec3<S>& x, S* U, Vec3<S>* a, Mat3<S>* H) const noexcept {
    // Per-lane accumulators, reduced once at the end.
    Block u = Block::Zero(), ax = u, ay = u, az = u, hxx = u, hyy = u, hzz = u, hxy = u, hxz = u, hyz = u;
    const Data& D = *d_;
    const size_t ne_blocks = D.ex[0].size() / B;
    for (size_t b = 0; b < ne_blocks; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const EdgeBlock e = edge_block(x, o);
      const Block L = e.log();
      const Block Exx = ld(D.E[0]), Eyy = ld(D.E[1]), Ezz = ld(D.E[2]), Exy = ld(D.E[3]), Exz = ld(D.E[4]),
                  Eyz = ld(D.E[5]);
      const Block Erx = Exx * e.rix + Exy * e.riy + Exz * e.riz;
      const Block Ery = Exy * e.rix + Eyy * e.riy + Eyz * e.riz;
      const Block Erz = Exz * e.rix + Eyz * e.riy + Ezz * e.riz;
      u += (e.rix * Erx + e.riy * Ery + e.riz * Erz) * L;
      ax -= Erx * L, ay -= Ery * L, az -= Erz * L;
      hxx += Exx * L, hyy += Eyy * L, hzz += Ezz * L, hxy += Exy * L, hxz += Exz * L, hyz += Eyz * L;
    }
    const size_t nf_blocks = D.fx[0].size() / B;
    for (size_t b = 0; b < nf_blocks; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const Block w = omega_block(x, b);
      const Block nx = ld(D.fn[0]), ny = ld(D.fn[1]), nz = ld(D.fn[2]);
      const Block d = nx * (ld(D.fx[0]) - x.x()) + ny * (ld(D.fx[1]) - x.y()) + nz * (ld(D.fx[2]) - x.z());
      const Block dw = d * w;
      u -= d * dw;
      ax += nx * dw, ay += ny * dw, az += nz * dw;
      hxx -= nx * nx * w, hyy -= ny * ny * w, hzz -= nz * nz * w;
      hxy -= nx * ny * w, hxz -= nx * nz * w, hyz -= ny * nz * w;
    }
    if (U) *U = G_rho_ / 2 * u.sum();
    if (a) *a = G_rho_ * Vec3<S>(ax.sum(), ay.sum(), az.sum());
    if (H) {
      const S xy = hxy.sum(), xz = hxz.sum(), yz = hyz.sum();
      *H << hxx.sum(), xy, xz, xy, hyy.sum(), yz, xz, yz, hzz.sum();
      *H *= G_rho_;
    }
  }

  // clang-format off
  /// grad_x tr((H - H_pm) J) for a symmetric J (field.hpp), minus the point-mass part, from
  ///   H = G rho (sum_e E_e L_e - sum_f F_f omega_f):
  ///   grad L_e     = 2 e (u_i + u_j) / (s^2 - e^2),
  ///                  u the unit vectors from x to the edge ends, s = r_i + r_j;
  ///   grad omega_f = sum over the face's edges (p, q) of
  ///                  (r_p x r_q)(r_p + r_q) / (r_p r_q (r_p r_q + r_p.r_q)),
  ///                  r = corner - x (the field of a unit current around the face).
  // clang-format on
  Vec3<S> coupling_gradient(const Vec3<S>& x, const Mat3<S>& J) const noexcept {
    const Data& D = *d_;
    Block gx = Block::Zero(), gy = gx, gz = gx;
    const S jxx = J(0, 0), jyy = J(1, 1), jzz = J(2, 2), jxy = J(0, 1) + J(1, 0), jxz = J(0, 2) + J(2, 0),
            jyz = J(1, 2) + J(2, 1);
    for (size_t b = 0; b < D.ex[0].size() / B; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const EdgeBlock e = edge_block(x, o);
      const Block tEJ = ld(D.E[0]) * jxx + ld(D.E[1]) * jyy + ld(D.E[2]) * jzz + ld(D.E[3]) * jxy +
                        ld(D.E[4]) * jxz + ld(D.E[5]) * jyz;
      const Block k = tEJ * 2 * e.len / ((e.s - e.len) * (e.s + e.len));
      gx += k * (e.rix / e.ri + e.rjx / e.rj), gy += k * (e.riy / e.ri + e.rjy / e.rj),
          gz += k * (e.riz / e.ri + e.rjz / e.rj);
    }
    for (size_t b = 0; b < D.fx[0].size() / B; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const Block nx = ld(D.fn[0]), ny = ld(D.fn[1]), nz = ld(D.fn[2]);
      const Block tFJ = nx * nx * J(0, 0) + ny * ny * J(1, 1) + nz * nz * J(2, 2) + nx * ny * jxy +
                        nx * nz * jxz + ny * nz * jyz;
      Block wx, wy, wz;
      face_corners(x, o).omega_gradient(wx, wy, wz);
      gx -= tFJ * wx, gy -= tFJ * wy, gz -= tFJ * wz;  // the -F omega term
    }
    return G_rho_ * Vec3<S>(gx.sum(), gy.sum(), gz.sum()) - detail::point_mass_coupling_gradient(mu(), x, J);
  }

  /// evaluate(x, nullptr, &a, &H), coupling_gradient(x, J) and inside(x) in one loop over the edges and one
  /// over the faces (FieldBase::wrench_terms): the distances to the corners, the edges' logarithms and the
  /// faces' solid angles are computed once instead of in five loops. Each accumulator adds the same terms,
  /// computed by the same expressions, in the same order as in the three functions (edges, then faces), so
  /// the results are theirs (bit-identical without FMA contraction; within round-off with it).
  bool wrench_terms(const Vec3<S>& x, const Mat3<S>& J, Vec3<S>& a, Mat3<S>& H, Vec3<S>& cg) const noexcept {
    const Data& D = *d_;
    Block ax = Block::Zero(), ay = ax, az = ax, hxx = ax, hyy = ax, hzz = ax, hxy = ax, hxz = ax, hyz = ax;
    Block gx = ax, gy = ax, gz = ax, wsum = ax;
    const S jxx = J(0, 0), jyy = J(1, 1), jzz = J(2, 2), jxy = J(0, 1) + J(1, 0), jxz = J(0, 2) + J(2, 0),
            jyz = J(1, 2) + J(2, 1);
    for (size_t b = 0; b < D.ex[0].size() / B; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const EdgeBlock e = edge_block(x, o);
      const Block L = e.log();
      const Block Exx = ld(D.E[0]), Eyy = ld(D.E[1]), Ezz = ld(D.E[2]), Exy = ld(D.E[3]), Exz = ld(D.E[4]),
                  Eyz = ld(D.E[5]);
      const Block Erx = Exx * e.rix + Exy * e.riy + Exz * e.riz;
      const Block Ery = Exy * e.rix + Eyy * e.riy + Eyz * e.riz;
      const Block Erz = Exz * e.rix + Eyz * e.riy + Ezz * e.riz;
      ax -= Erx * L, ay -= Ery * L, az -= Erz * L;
      hxx += Exx * L, hyy += Eyy * L, hzz += Ezz * L, hxy += Exy * L, hxz += Exz * L, hyz += Eyz * L;
      const Block tEJ = ld(D.E[0]) * jxx + ld(D.E[1]) * jyy + ld(D.E[2]) * jzz + ld(D.E[3]) * jxy +
                        ld(D.E[4]) * jxz + ld(D.E[5]) * jyz;
      const Block k = tEJ * 2 * e.len / ((e.s - e.len) * (e.s + e.len));
      gx += k * (e.rix / e.ri + e.rjx / e.rj), gy += k * (e.riy / e.ri + e.rjy / e.rj),
          gz += k * (e.riz / e.ri + e.rjz / e.rj);
    }
    for (size_t b = 0; b < D.fx[0].size() / B; ++b) {
      const size_t o = b * B;
      auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
      const FaceCorners c = face_corners(x, o);  // omega_block's and the coupling's
      const Block w = c.omega();
      wsum += w;
      const Block nx = ld(D.fn[0]), ny = ld(D.fn[1]), nz = ld(D.fn[2]);
      const Block d = nx * (ld(D.fx[0]) - x.x()) + ny * (ld(D.fx[1]) - x.y()) + nz * (ld(D.fx[2]) - x.z());
      const Block dw = d * w;
      ax += nx * dw, ay += ny * dw, az += nz * dw;
      hxx -= nx * nx * w, hyy -= ny * ny * w, hzz -= nz * nz * w;
      hxy -= nx * ny * w, hxz -= nx * nz * w, hyz -= ny * nz * w;
      const Block tFJ = nx * nx * J(0, 0) + ny * ny * J(1, 1) + nz * nz * J(2, 2) + nx * ny * jxy +
                        nx * nz * jxz + ny * nz * jyz;
      Block wx, wy, wz;
      c.omega_gradient(wx, wy, wz);
      gx -= tFJ * wx, gy -= tFJ * wy, gz -= tFJ * wz;
    }
    a = G_rho_ * Vec3<S>(ax.sum(), ay.sum(), az.sum());
    const S xy = hxy.sum(), xz = hxz.sum(), yz = hyz.sum();
    H << hxx.sum(), xy, xz, xy, hyy.sum(), yz, xz, yz, hzz.sum();
    H *= G_rho_;
    cg = G_rho_ * Vec3<S>(gx.sum(), gy.sum(), gz.sum()) - detail::point_mass_coupling_gradient(mu(), x, J);
    return wsum.sum() > S(2 * 3.14159265358979323846);
  }

 private:
  explicit Polyhedron(const TriMesh& m) {
    volume_ = check_mesh(m.vertices, m.faces);
    const auto& V = m.vertices;
    const auto& F = m.faces;
    nv_ = static_cast<int>(V.size());
    nf_ = static_cast<int>(F.size());
    // Centre of mass: volume-weighted tetrahedron centroids.
    com_.setZero();
    for (const auto& t : F) com_ += V[t[0]].dot(V[t[1]].cross(V[t[2]])) * (V[t[0]] + V[t[1]] + V[t[2]]) / 4.0;
    com_ /= 6.0 * volume_;
    std::vector<Eigen::Vector3d> normal(F.size());
    for (size_t f = 0; f < F.size(); ++f)
      normal[f] = (V[F[f][1]] - V[F[f][0]]).cross(V[F[f][2]] - V[F[f][0]]).normalized();
    // Each undirected edge once, with the face on each side (check_mesh guarantees exactly two).
    std::unordered_map<std::uint64_t, int> first_face;
    first_face.reserve(F.size() * 3);
    auto key = [](int i, int j) {
      return (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j);
    };
    struct Edge {
      int i, j, fa, fb;
    };
    std::vector<Edge> edges;
    for (size_t f = 0; f < F.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int i = F[f][k], j = F[f][(k + 1) % 3];
        const auto it = first_face.find(key(j, i));
        if (it != first_face.end())
          edges.push_back({j, i, it->second, static_cast<int>(f)});  // the earlier face traverses j -> i
        else
          first_face[key(i, j)] = static_cast<int>(f);
      }
    ne_ = static_cast<int>(edges.size());
    auto data = std::make_shared<Data>();
    auto& ex_ = data->ex;
    auto& elen_ = data->elen;
    auto& E_ = data->E;
    auto& fx_ = data->fx;
    auto& fn_ = data->fn;
    const size_t ne_pad = (edges.size() + B - 1) / B * B, nf_pad = (F.size() + B - 1) / B * B;
    for (int k = 0; k < 6; ++k) ex_[k].assign(ne_pad, S(V[0](k % 3)));  // padding: a zero-length edge at V0
    elen_.assign(ne_pad, S(0));
    for (auto& v : E_) v.assign(ne_pad, S(0));  // padding contributes exactly zero
    for (size_t e = 0; e < edges.size(); ++e) {
      const Edge& ed = edges[e];
      // Face fa traverses i -> j (it was stored under key(i, j)); face fb traverses j -> i.
      const Eigen::Vector3d t = V[ed.j] - V[ed.i];
      const Eigen::Vector3d na = normal[ed.fa], nb = normal[ed.fb];
      const Eigen::Vector3d ea = t.cross(na).normalized(), eb = (-t).cross(nb).normalized();
      Eigen::Matrix3d Em = na * ea.transpose() + nb * eb.transpose();
      Em = (Em + Em.transpose()) / 2;  // symmetric in exact arithmetic (W&S 1997)
      for (int k = 0; k < 3; ++k) ex_[k][e] = S(V[ed.i](k)), ex_[3 + k][e] = S(V[ed.j](k));
      elen_[e] = S(t.norm());
      E_[0][e] = S(Em(0, 0)), E_[1][e] = S(Em(1, 1)), E_[2][e] = S(Em(2, 2));
      E_[3][e] = S(Em(0, 1)), E_[4][e] = S(Em(0, 2)), E_[5][e] = S(Em(1, 2));
    }
    // Faces: the three corners and the unit normal; padding: a point face at V0 (solid angle exactly 0).
    for (int k = 0; k < 9; ++k) fx_[k].assign(nf_pad, S(V[0](k % 3)));
    for (auto& v : fn_) v.assign(nf_pad, S(0));
    for (size_t f = 0; f < F.size(); ++f)
      for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) fx_[3 * c + k][f] = S(V[F[f][c]](k));
        fn_[c][f] = S(normal[f](c));
      }
    d_ = std::move(data);
  }

  /// One block of B edges seen from x: the vectors to the ends i, j, their lengths, the edge's length and
  /// s = r_i + r_j (the one place evaluate, coupling_gradient and wrench_terms form them).
  struct EdgeBlock {
    Block rix, riy, riz, rjx, rjy, rjz, ri, rj, len, s;
    Block log() const noexcept { return ((s + len) / (s - len)).log(); }  // L_e
  };
  EdgeBlock edge_block(const Vec3<S>& x, size_t o) const noexcept {
    const Data& D = *d_;
    auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
    EdgeBlock e;
    e.rix = ld(D.ex[0]) - x.x(), e.riy = ld(D.ex[1]) - x.y(), e.riz = ld(D.ex[2]) - x.z();
    e.rjx = ld(D.ex[3]) - x.x(), e.rjy = ld(D.ex[4]) - x.y(), e.rjz = ld(D.ex[5]) - x.z();
    e.ri = (e.rix * e.rix + e.riy * e.riy + e.riz * e.riz).sqrt();
    e.rj = (e.rjx * e.rjx + e.rjy * e.rjy + e.rjz * e.rjz).sqrt();
    e.len = ld(D.elen), e.s = e.ri + e.rj;
    return e;
  }

  /// One block of B faces seen from x: the corners a, b, c (index 0, 1, 2) relative to x and their
  /// distances (the one place the solid angle and the coupling's omega gradient form them).
  struct FaceCorners {
    Block cx[3], cy[3], cz[3], rc[3];
    Block omega() const noexcept { return omega_from_corners(cx, cy, cz, rc); }
    /// grad omega_f = sum over the edges (p, q) of (r_p x r_q)(r_p + r_q) / (r_p r_q (r_p r_q + r_p.r_q)).
    void omega_gradient(Block& wx, Block& wy, Block& wz) const noexcept {
      wx = Block::Zero(), wy = wx, wz = wx;
      for (int e = 0; e < 3; ++e) {
        const int p = e, q = (e + 1) % 3;
        const Block &px = cx[p], &py = cy[p], &pz = cz[p], &qx = cx[q], &qy = cy[q], &qz = cz[q];
        const Block prq = rc[p] * rc[q];
        // Padding faces (all corners at one point) give 0/0 here; their F_f is 0, so mask them out.
        const Block den = prq * (prq + px * qx + py * qy + pz * qz);
        const Block f = (den > S(0)).select((rc[p] + rc[q]) / den, Block::Zero());
        wx += f * (py * qz - pz * qy), wy += f * (pz * qx - px * qz), wz += f * (px * qy - py * qx);
      }
    }
  };
  FaceCorners face_corners(const Vec3<S>& x, size_t o) const noexcept {
    const Data& D = *d_;
    auto ld = [&](const std::vector<S>& v) { return Eigen::Map<const Block>(v.data() + o); };
    FaceCorners c;
    for (int k = 0; k < 3; ++k) {
      c.cx[k] = ld(D.fx[3 * k]) - x.x(), c.cy[k] = ld(D.fx[3 * k + 1]) - x.y(),
      c.cz[k] = ld(D.fx[3 * k + 2]) - x.z();
      c.rc[k] = (c.cx[k] * c.cx[k] + c.cy[k] * c.cy[k] + c.cz[k] * c.cz[k]).sqrt();
    }
    return c;
  }

  Block omega_block(const Vec3<S>& x, size_t b) const noexcept { return face_corners(x, b * B).omega(); }

  /// The solid angles of a block of faces from their corners a, b, c (index 0, 1, 2) relative to the field
  /// point and the corners' distances (van Oosterom & Strackee, header).
  static Block omega_from_corners(const Block (&cx)[3], const Block (&cy)[3], const Block (&cz)[3],
                                  const Block (&rc)[3]) noexcept {
    const Block &ax = cx[0], &ay = cy[0], &az = cz[0], &bx = cx[1], &by = cy[1], &bz = cz[1];
    const Block &qx = cx[2], &qy = cy[2], &qz = cz[2];
    const Block &ra = rc[0], &rb = rc[1], &rr = rc[2];
    const Block num = ax * (by * qz - bz * qy) + ay * (bz * qx - bx * qz) + az * (bx * qy - by * qx);
    const Block den = ra * rb * rr + ra * (bx * qx + by * qy + bz * qz) + rb * (qx * ax + qy * ay + qz * az) +
                      rr * (ax * bx + ay * by + az * bz);
    return 2 * detail::atan2_array(num, den);
  }

  // The precomputed mesh tables, immutable and shared: copies of a Polyhedron (e.g. inside a gravity Model)
  // cost no allocation.
  struct Data {
    std::array<std::vector<S>, 6> ex;  // edge endpoints i (x, y, z), j (x, y, z)
    std::vector<S> elen;
    std::array<std::vector<S>, 6> E;   // edge dyads xx, yy, zz, xy, xz, yz
    std::array<std::vector<S>, 9> fx;  // face corners a, b, c
    std::array<std::vector<S>, 3> fn;  // face unit normals
  };
  double volume_ = 0;
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero();
  S G_rho_ = S(0);
  int nv_ = 0, nf_ = 0, ne_ = 0;
  std::shared_ptr<const Data> d_;
};

/// The field of an OBJ/PLY mesh file with total GM = mu (a scenario's [gravity] model = "polyhedron").
/// Throws std::invalid_argument on a missing/bad file or a mesh that fails check_mesh.
template <class S = double>
inline Polyhedron<S> load_polyhedron(const std::string& path, S mu) {
  return Polyhedron<S>::from_mu(read_mesh(path), mu);
}

}  // namespace tse3gnc::gravity

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
