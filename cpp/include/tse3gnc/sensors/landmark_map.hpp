// The landmark map (docs/design.md, sensors): surface points fixed to the rotating body, each with an id, a
// position and an outward unit normal in B. Generated from the shape (spread over the surface) or read from
// a text file; the map error (the map is known only to some accuracy) is applied to a copy used as the
// truth, while the filter keeps the nominal map.
// Setup-time code: it allocates, and throws std::invalid_argument naming the file/line/field.
//
// File format: one landmark per line, "id x y z nx ny nz" (metres in B; the normal need not be unit, it
// is normalised), separated by blanks or commas; '#' starts a comment; blank lines are skipped.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/invalid_argument.hpp"
#include "tse3gnc/sensors/check.hpp"
#include "tse3gnc/sim/random.hpp"

namespace tse3gnc::sensors {

template <class S>
struct LandmarkMap {
  std::vector<long> id;
  std::vector<Vec3<S>> position;  ///< in B [m]
  std::vector<Vec3<S>> normal;    ///< outward unit normal in B

  int size() const noexcept { return static_cast<int>(id.size()); }

  /// Same lengths, at least one landmark, finite positions, unit normals, distinct ids.
  void validate() const {
    if (id.empty()) raise_invalid_argument("landmarks: the map is empty (expected at least 1 landmark)");
    if (position.size() != id.size() || normal.size() != id.size())
      raise_invalid_argument("landmarks: id, position and normal must have the same length");
    std::unordered_map<long, size_t> seen;
    for (size_t k = 0; k < id.size(); ++k) {
      const std::string at = "landmarks[" + std::to_string(k) + "]";
      check::finite<S, 3>(position[k], at + ".position");
      check::unit<S>(normal[k], at + ".normal");
      const auto ins = seen.emplace(id[k], k);
      if (!ins.second)
        raise_invalid_argument(at + ".id: duplicate id " + std::to_string(id[k]) + " (also landmarks[" +
                               std::to_string(ins.first->second) + "])");
    }
  }

  /// n landmarks spread over the surface, deterministic from the seed: 16 n candidate points drawn
  /// uniformly by area (a face by its area, then a uniform point in it), then farthest-point selection
  /// (each next landmark is the candidate farthest from those already chosen), so they are evenly spaced.
  /// Normals are the faces' outward normals; ids 0 .. n-1.
  static LandmarkMap generate(const geometry::Shape<S>& shape, int n, std::uint64_t seed) {
    if (n < 1) raise_invalid_argument("landmarks.count must be >= 1, got " + std::to_string(n));
    sim::Rng rng(seed);
    const int nf = shape.face_count();
    std::vector<double> cum(static_cast<size_t>(nf));
    double total = 0;
    for (int f = 0; f < nf; ++f) cum[static_cast<size_t>(f)] = total += static_cast<double>(shape.area(f));
    const size_t m = static_cast<size_t>(16) * static_cast<size_t>(n);
    std::vector<Vec3<S>> cand(m);
    std::vector<int> cface(m);
    for (size_t k = 0; k < m; ++k) {
      const double pick = rng.uniform() * total;
      const int f =
          std::min(nf - 1, static_cast<int>(std::upper_bound(cum.begin(), cum.end(), pick) - cum.begin()));
      const double r1 = std::sqrt(rng.uniform()), r2 = rng.uniform();
      cand[k] = S(1 - r1) * shape.vertex(f, 0) + S(r1 * (1 - r2)) * shape.vertex(f, 1) +
                S(r1 * r2) * shape.vertex(f, 2);
      cface[k] = f;
    }
    LandmarkMap map;
    std::vector<S> dmin(m, std::numeric_limits<S>::infinity());
    size_t next = 0;
    for (int j = 0; j < n; ++j) {
      map.id.push_back(j);
      map.position.push_back(cand[next]);
      map.normal.push_back(shape.normal(cface[next]));
      const Vec3<S> p = cand[next];
      size_t far = 0;
      for (size_t k = 0; k < m; ++k) {
        dmin[k] = std::min(dmin[k], (cand[k] - p).squaredNorm());
        if (dmin[k] > dmin[far]) far = k;
      }
      next = far;
    }
    return map;
  }

  static LandmarkMap read(const std::string& path) {
    std::ifstream in(path);
    if (!in) raise_invalid_argument("cannot open landmark file '" + path + "'");
    static const char* const names[7] = {"id", "x", "y", "z", "nx", "ny", "nz"};
    LandmarkMap map;
    std::unordered_map<long, int> first_line;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      auto fail = [&](const std::string& why) {
        raise_invalid_argument("landmark file '" + path + "', line " + std::to_string(lineno) + ": " + why);
      };
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream ls(line);
      std::vector<std::string> tok;
      for (std::string t; ls >> t;) tok.push_back(t);
      if (tok.empty()) continue;
      if (tok.size() != 7) fail("expected 7 fields 'id x y z nx ny nz', got " + std::to_string(tok.size()));
      char* end = nullptr;
      const long id = std::strtol(tok[0].c_str(), &end, 10);
      if (end == tok[0].c_str() || *end != '\0') fail("field 'id' must be an integer, got '" + tok[0] + "'");
      double v[6];
      for (int k = 0; k < 6; ++k) {
        const std::string& t = tok[static_cast<size_t>(k + 1)];
        v[k] = std::strtod(t.c_str(), &end);
        if (end == t.c_str() || *end != '\0' || !std::isfinite(v[k]))
          fail(std::string("field '") + names[k + 1] + "' must be a finite number, got '" + t + "'");
      }
      const auto ins = first_line.emplace(id, lineno);
      if (!ins.second)
        fail("field 'id': duplicate id " + std::to_string(id) + " (first on line " +
             std::to_string(ins.first->second) + ")");
      const Vec3<S> nrm = Vec3<S>(static_cast<S>(v[3]), static_cast<S>(v[4]), static_cast<S>(v[5]));
      if (!(nrm.norm() > S(0))) fail("fields 'nx ny nz': the normal must not be zero");
      map.id.push_back(id);
      map.position.push_back(Vec3<S>(static_cast<S>(v[0]), static_cast<S>(v[1]), static_cast<S>(v[2])));
      map.normal.push_back(nrm.normalized());
    }
    if (map.id.empty()) raise_invalid_argument("landmark file '" + path + "': no landmarks");
    return map;
  }

  void write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) raise_invalid_argument("cannot write landmark file '" + path + "'");
    out << "# tse3gnc landmark map: id x y z nx ny nz (metres, body-fixed frame B; outward unit normal)\n";
    out.precision(17);
    for (size_t k = 0; k < id.size(); ++k)
      out << id[k] << ' ' << position[k](0) << ' ' << position[k](1) << ' ' << position[k](2) << ' '
          << normal[k](0) << ' ' << normal[k](1) << ' ' << normal[k](2) << '\n';
  }

  /// The truth map of a map known to sigma [m] per axis: positions + N(0, sigma^2 I) (deterministic from
  /// the seed); ids and normals unchanged.
  LandmarkMap perturbed(S sigma, std::uint64_t seed) const {
    check::non_negative<S>(sigma, "landmarks.map_sigma_m");
    LandmarkMap out = *this;
    sim::Rng rng(seed);
    for (auto& p : out.position)
      for (int i = 0; i < 3; ++i) p(i) += sigma * S(rng.normal());
    return out;
  }
};

}  // namespace tse3gnc::sensors
