// Reader of spherical-harmonic coefficient files (the common "n m Cnm Snm" text format).
//
//   # comment lines start with '#' (or '%'); commas count as blanks
//   r_ref 282.5            reference radius [m]       (aliases: reference_radius, radius)
//   mu 5.2                 GM [m^3/s^2]              (alias: gm)
//   normalized 1           1/true: fully normalized (4 pi), 0/false: unnormalized
//   2 0 -0.0279809 0.0     n m Cnm Snm [sigma_C sigma_S ...: extra columns are ignored]
//
// Missing (n, m) entries are zero, except C00 = 1 when the file omits it; a repeated (n, m) or header is an
// error, as are non-finite numbers and degrees above kShFileMaxDegree (after the max_degree truncation).
// Construction-time code: it does file I/O and allocates. The error-code path (parse_sh_text,
// try_read_sh_file -> ShResult) never throws; read_sh_file and load_spherical_harmonics throw
// std::invalid_argument with the same message (file, line and reason).
#pragma once

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "tse3gnc/dynamics/gravity/spherical_harmonics.hpp"
#include "tse3gnc/invalid_argument.hpp"
#include "tse3gnc/io/text.hpp"

namespace tse3gnc::gravity {

/// The largest degree the reader stores (a (N+1)^2 table of C and S each); rows above max_degree are
/// skipped before this check, so a larger file can be read truncated.
inline constexpr int kShFileMaxDegree = 360;

struct ShCoefficients {
  double mu = 0.0;
  double r_ref = 0.0;
  bool normalized = false;
  Eigen::MatrixXd C, S;  // (N+1) x (N+1), lower triangle used
  int degree() const { return static_cast<int>(C.rows()) - 1; }
};

/// Parsed coefficients or the reason there are none (error empty on success).
struct ShResult {
  ShCoefficients coefficients;
  std::string error;
  explicit operator bool() const noexcept { return error.empty(); }
};

/// Parse coefficient text; max_degree >= 0 truncates the expansion at that degree.
inline ShResult parse_sh_text(std::string_view text, const std::string& name = "coefficient text",
                              int max_degree = -1) {
  ShResult res;
  io::Lines lines(text);
  auto fail = [&](const std::string& why) {
    res.error = "coefficient file '" + name + "', line " + std::to_string(lines.number()) + ": " + why;
    return res;
  };
  struct Row {
    int n, m, line;
    double c, s;
  };
  std::vector<Row> rows;
  ShCoefficients& out = res.coefficients;
  int line_mu = 0, line_r = 0, line_norm = 0, nmax = 0;
  bool have_c00 = false;
  std::string_view line, first, val;
  while (lines.next(line)) {
    io::Tokens ts(line, /*commas=*/true);
    if (!ts.next(first) || first[0] == '#' || first[0] == '%') continue;
    std::string key(first);
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char ch) { return std::tolower(ch); });
    if (std::isalpha(static_cast<unsigned char>(key[0]))) {
      if (!ts.next(val)) return fail("keyword " + io::quote(first) + " without a value");
      auto once = [&](int& seen, const char* what) {
        if (seen) return std::string(what) + " given twice (first on line " + std::to_string(seen) + ")";
        seen = lines.number();
        return std::string();
      };
      std::string dup;
      if (key == "r_ref" || key == "reference_radius" || key == "radius") {
        if (!(dup = once(line_r, "r_ref")).empty()) return fail(dup);
        if (!io::parse_finite(val, out.r_ref))
          return fail("r_ref must be a finite number, got " + io::quote(val));
        if (!(out.r_ref > 0)) return fail("r_ref must be > 0");
      } else if (key == "mu" || key == "gm") {
        if (!(dup = once(line_mu, "mu")).empty()) return fail(dup);
        if (!io::parse_finite(val, out.mu)) return fail("mu must be a finite number, got " + io::quote(val));
        if (!(out.mu > 0)) return fail("mu must be > 0");
      } else if (key == "normalized" || key == "normalised") {
        if (!(dup = once(line_norm, "normalized")).empty()) return fail(dup);
        std::string v(val);
        std::transform(v.begin(), v.end(), v.begin(), [](unsigned char ch) { return std::tolower(ch); });
        if (v == "1" || v == "true" || v == "yes")
          out.normalized = true;
        else if (v == "0" || v == "false" || v == "no")
          out.normalized = false;
        else
          return fail("normalized must be 0/1/true/false, got " + io::quote(val));
      } else {
        return fail("unknown keyword " + io::quote(first) + " (expected r_ref, mu, normalized)");
      }
      continue;
    }
    // A data row: the degree and order as integers (a "2.0" written by a float formatter is accepted).
    Row r{};
    r.line = lines.number();
    double nm[2];
    std::string_view t = first;
    for (int k = 0; k < 2; ++k) {
      if (k == 1 && !ts.next(t)) return fail("expected 'n m Cnm Snm'");
      if (!io::parse_finite(t, nm[k]) || nm[k] != std::floor(nm[k]) || nm[k] < 0 || nm[k] > 1e9)
        return fail(std::string(k ? "order m " : "degree n ") + io::quote(t) + " is not an integer >= 0");
    }
    if (nm[1] > nm[0]) return fail("need integers 0 <= m <= n");
    std::string_view tc, tsn;
    if (!ts.next(tc) || !ts.next(tsn)) return fail("expected 'n m Cnm Snm'");
    if (!io::parse_finite(tc, r.c)) return fail("Cnm " + io::quote(tc) + " is not a finite number");
    if (!io::parse_finite(tsn, r.s)) return fail("Snm " + io::quote(tsn) + " is not a finite number");
    if (max_degree >= 0 && nm[0] > max_degree) continue;
    if (nm[0] > kShFileMaxDegree)
      return fail("degree " + io::quote(first) + " exceeds the reader's limit " +
                  std::to_string(kShFileMaxDegree) + " (truncate with max_degree)");
    r.n = static_cast<int>(nm[0]);
    r.m = static_cast<int>(nm[1]);
    if (r.n == 0) have_c00 = true;
    nmax = std::max(nmax, r.n);
    rows.push_back(r);
  }
  auto fail_file = [&](const std::string& why) {
    res.error = "coefficient file '" + name + "': " + why;
    return res;
  };
  if (!line_r) return fail_file("missing 'r_ref' header");
  if (!line_mu) return fail_file("missing 'mu' header");
  if (!line_norm) return fail_file("missing 'normalized' header");
  out.C = Eigen::MatrixXd::Zero(nmax + 1, nmax + 1);
  out.S = Eigen::MatrixXd::Zero(nmax + 1, nmax + 1);
  Eigen::MatrixXi seen = Eigen::MatrixXi::Zero(nmax + 1, nmax + 1);
  if (!have_c00) out.C(0, 0) = 1.0;
  for (const Row& r : rows) {
    if (seen(r.n, r.m))
      return fail_file("line " + std::to_string(r.line) + ": (n, m) = (" + std::to_string(r.n) + ", " +
                       std::to_string(r.m) + ") given twice (first on line " +
                       std::to_string(seen(r.n, r.m)) + ")");
    seen(r.n, r.m) = r.line;
    out.C(r.n, r.m) = r.c;
    out.S(r.n, r.m) = r.s;
  }
  return res;
}

/// Read a coefficient file through the error-code path.
inline ShResult try_read_sh_file(const std::string& path, int max_degree = -1) {
  std::string text;
  if (!io::read_file(path, text).empty()) {
    ShResult r;
    r.error = "cannot open coefficient file '" + path + "'";
    return r;
  }
  return parse_sh_text(text, path, max_degree);
}

/// Parse a coefficient file (throws std::invalid_argument naming the file, line and reason).
inline ShCoefficients read_sh_file(const std::string& path, int max_degree = -1) {
  ShResult r = try_read_sh_file(path, max_degree);
  if (!r) raise_invalid_argument(r.error);
  return std::move(r.coefficients);
}

/// Build the field from a file (throws std::invalid_argument on a bad file or a degree above Nmax).
template <class S = double, int Nmax = 48>
inline SphericalHarmonics<S, Nmax> load_spherical_harmonics(const std::string& path, int max_degree = -1) {
  const ShCoefficients c = read_sh_file(path, max_degree);
  return SphericalHarmonics<S, Nmax>(S(c.mu), S(c.r_ref), c.C.cast<S>(), c.S.cast<S>(), c.normalized);
}

}  // namespace tse3gnc::gravity
