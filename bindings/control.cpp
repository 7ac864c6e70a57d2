// Bindings of the control area (work in progress: filled in by the control issue).
#include "bindings.hpp"

namespace tse3gnc {
void bind_control(pybind11::module_ m) { (void)m; }
}  // namespace tse3gnc
