// Bindings of the dynamics area (work in progress: filled in by the dynamics issue).
#include "bindings.hpp"

namespace tse3gnc {
void bind_dynamics(pybind11::module_ m) { (void)m; }
}  // namespace tse3gnc
