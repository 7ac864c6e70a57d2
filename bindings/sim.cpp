// Bindings of the sim area (work in progress: filled in by the sim issue).
#include "bindings.hpp"

namespace tse3gnc {
void bind_sim(pybind11::module_ m) { (void)m; }
}  // namespace tse3gnc
