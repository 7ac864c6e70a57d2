// Bindings of the lie area (work in progress: filled in by the lie issue).
#include "bindings.hpp"

namespace tse3gnc {
void bind_lie(pybind11::module_ m) { (void)m; }
}  // namespace tse3gnc
