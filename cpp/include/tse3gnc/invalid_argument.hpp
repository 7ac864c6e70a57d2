// The one way a constructor reports an invalid argument: std::invalid_argument with the message when the
// translation unit has exceptions, else (-fno-exceptions, the embedded build) the message on stderr and
// std::abort(), as the standard library does there. Embedded code validates first through the error-code
// paths (e.g. gravity::mesh_error, gravity::parse_sh_text) so that this is never reached.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#include <stdexcept>
#define TSE3GNC_HAS_EXCEPTIONS 1
#else
#define TSE3GNC_HAS_EXCEPTIONS 0
#endif

namespace tse3gnc {

[[noreturn]] inline void raise_invalid_argument(const std::string& what) {
#if TSE3GNC_HAS_EXCEPTIONS
  throw std::invalid_argument(what);
#else
  std::fprintf(stderr, "tse3gnc: invalid argument: %s\n", what.c_str());
  std::abort();
#endif
}

}  // namespace tse3gnc
