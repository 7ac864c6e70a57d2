// Bindings of the filter area (work in progress: filled in by the filter issue).
#include "bindings.hpp"

namespace tse3gnc {
void bind_filter(pybind11::module_ m) { (void)m; }
}  // namespace tse3gnc
