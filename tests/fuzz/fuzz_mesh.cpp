// libFuzzer target: the OBJ and PLY mesh parsers and the gravity-mesh checks on arbitrary bytes. The first
// byte picks the format (even: OBJ, odd: PLY); the rest is the file. Properties checked on every input
// besides "no crash, hang or sanitizer report": a parse either fails with a message or yields a mesh whose
// indices are in range and whose vertices are finite; mesh_error either fails or reports a finite positive
// volume; the throwing API agrees with the error-code one.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "tse3gnc/dynamics/gravity/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tse3gnc::gravity;
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const bool ply = data[0] & 1;
  const MeshResult r = ply ? parse_ply_text(text, "fuzz.ply") : parse_obj_text(text, "fuzz.obj");
  if (!r) {
    if (r.error.empty()) std::abort();
    return 0;
  }
  const long nv = static_cast<long>(r.mesh.vertices.size());
  for (const auto& v : r.mesh.vertices)
    if (!v.allFinite()) std::abort();
  for (const auto& f : r.mesh.faces)
    for (int i : f)
      if (i < 0 || i >= nv) std::abort();
  double vol = -1;
  const std::string err = mesh_error(r.mesh.vertices, r.mesh.faces, &vol);
  if (err.empty() && !(std::isfinite(vol) && vol > 0)) std::abort();
  bool threw = false;
  try {
    check_mesh(r.mesh.vertices, r.mesh.faces);
  } catch (const std::invalid_argument& e) {
    threw = true;
    if (err != e.what()) std::abort();
  }
  if (threw == err.empty()) std::abort();
  return 0;
}
