// Reader of spherical-harmonic coefficient files (the common "n m Cnm Snm" text format).
//
//   # comment lines start with '#' (or '%'); commas count as blanks
//   r_ref 282.5            reference radius [m]       (aliases: reference_radius, radius)
//   mu 5.2                 GM [m^3/s^2]              (alias: gm)
//   normalized 1           1/true: fully normalized (4 pi), 0/false: unnormalized
//   2 0 -0.0279809 0.0     n m Cnm Snm [sigma_C sigma_S ...: extra columns are ignored]
//
// Missing (n, m) entries are zero, except C00 = 1 when the file omits it. Construction-time code: it does
// file I/O, allocates and throws std::invalid_argument with the file, line and reason.
#pragma once

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"

namespace tse3gnc::gravity {

struct ShCoefficients {
  double mu = 0.0;
  double r_ref = 0.0;
  bool normalized = false;
  Eigen::MatrixXd C, S;  // (N+1) x (N+1), lower triangle used
  int degree() const { return static_cast<int>(C.rows()) - 1; }
};

/// Parse a coefficient file; max_degree >= 0 truncates the expansion at that degree.
inline ShCoefficients read_sh_file(const std::string& path, int max_degree = -1) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open coefficient file '" + path + "'");
  auto fail = [&](int line, const std::string& why) {
    throw std::invalid_argument("coefficient file '" + path + "', line " + std::to_string(line) + ": " + why);
  };
  struct Row {
    int n, m;
    double c, s;
  };
  std::vector<Row> rows;
  ShCoefficients out;
  bool have_mu = false, have_r = false, have_norm = false, have_c00 = false;
  std::string line;
  int lineno = 0, nmax = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    std::string first;
    if (!(ls >> first) || first[0] == '#' || first[0] == '%') continue;
    std::string key = first;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (std::isalpha(static_cast<unsigned char>(key[0]))) {
      std::string val;
      if (!(ls >> val)) fail(lineno, "keyword '" + first + "' without a value");
      if (key == "r_ref" || key == "reference_radius" || key == "radius") {
        try {
          out.r_ref = std::stod(val);
        } catch (...) {
          fail(lineno, "r_ref must be a number, got '" + val + "'");
        }
        if (!(out.r_ref > 0)) fail(lineno, "r_ref must be > 0");
        have_r = true;
      } else if (key == "mu" || key == "gm") {
        try {
          out.mu = std::stod(val);
        } catch (...) {
          fail(lineno, "mu must be a number, got '" + val + "'");
        }
        if (!(out.mu > 0)) fail(lineno, "mu must be > 0");
        have_mu = true;
      } else if (key == "normalized" || key == "normalised") {
        std::transform(val.begin(), val.end(), val.begin(),
                       [](unsigned char ch) { return std::tolower(ch); });
        if (val == "1" || val == "true" || val == "yes")
          out.normalized = true;
        else if (val == "0" || val == "false" || val == "no")
          out.normalized = false;
        else
          fail(lineno, "normalized must be 0/1/true/false, got '" + val + "'");
        have_norm = true;
      } else {
        fail(lineno, "unknown keyword '" + first + "' (expected r_ref, mu, normalized)");
      }
      continue;
    }
    std::istringstream rs(line);
    double n_d, m_d;
    Row r{};
    if (!(rs >> n_d >> m_d >> r.c >> r.s)) fail(lineno, "expected 'n m Cnm Snm'");
    if (n_d != static_cast<int>(n_d) || m_d != static_cast<int>(m_d) || m_d < 0 || m_d > n_d)
      fail(lineno, "need integers 0 <= m <= n");
    r.n = static_cast<int>(n_d);
    r.m = static_cast<int>(m_d);
    if (max_degree >= 0 && r.n > max_degree) continue;
    if (r.n == 0) have_c00 = true;
    nmax = std::max(nmax, r.n);
    rows.push_back(r);
  }
  if (!have_r) throw std::invalid_argument("coefficient file '" + path + "': missing 'r_ref' header");
  if (!have_mu) throw std::invalid_argument("coefficient file '" + path + "': missing 'mu' header");
  if (!have_norm) throw std::invalid_argument("coefficient file '" + path + "': missing 'normalized' header");
  out.C = Eigen::MatrixXd::Zero(nmax + 1, nmax + 1);
  out.S = Eigen::MatrixXd::Zero(nmax + 1, nmax + 1);
  if (!have_c00) out.C(0, 0) = 1.0;
  for (const Row& r : rows) {
    out.C(r.n, r.m) = r.c;
    out.S(r.n, r.m) = r.s;
  }
  return out;
}

/// Build the field from a file (throws std::invalid_argument on a bad file or a degree above Nmax).
template <class S = double, int Nmax = 48>
inline SphericalHarmonics<S, Nmax> load_spherical_harmonics(const std::string& path, int max_degree = -1) {
  const ShCoefficients c = read_sh_file(path, max_degree);
  return SphericalHarmonics<S, Nmax>(S(c.mu), S(c.r_ref), c.C.cast<S>(), c.S.cast<S>(), c.normalized);
}

}  // namespace tse3gnc::gravity
