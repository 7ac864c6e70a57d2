// libFuzzer target: the spherical-harmonic coefficient reader on arbitrary bytes. The first byte sets the
// truncation degree (0..254; 255: none); the rest is the file. Besides "no crash, hang or sanitizer report":
// a parse either fails with a message or yields finite positive mu and r_ref, finite square C and S of
// degree <= the truncation and the reader's limit; the field is then built from them when small enough
// (the SphericalHarmonics constructor accepts, or rejects with std::invalid_argument) and evaluated.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "tse3gnc/dynamics/gravity/sh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tse3gnc::gravity;
  if (size < 1) return 0;
  const int max_degree = data[0] == 255 ? -1 : data[0];
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const ShResult r = parse_sh_text(text, "fuzz.txt", max_degree);
  if (!r) {
    if (r.error.empty()) std::abort();
    return 0;
  }
  const ShCoefficients& c = r.coefficients;
  if (!(std::isfinite(c.mu) && c.mu > 0 && std::isfinite(c.r_ref) && c.r_ref > 0)) std::abort();
  if (c.C.rows() < 1 || c.C.rows() != c.C.cols() || c.S.rows() != c.C.rows() || c.S.cols() != c.C.cols())
    std::abort();
  if (c.degree() > kShFileMaxDegree || (max_degree >= 0 && c.degree() > max_degree)) std::abort();
  if (!c.C.allFinite() || !c.S.allFinite()) std::abort();
  if (c.degree() <= 8) {
    try {
      const SphericalHarmonics<double, 8> sh(c.mu, c.r_ref, c.C, c.S, c.normalized);
      const Eigen::Vector3d x(3 * c.r_ref, -2 * c.r_ref, c.r_ref);
      volatile double u = sh.potential(x);  // must not trap; may overflow to inf for absurd coefficients
      (void)u;
    } catch (const std::invalid_argument&) {
      // C00 != 1 in the file: rejected by the constructor's own check.
    }
  }
  return 0;
}
