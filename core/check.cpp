// The failure path of PH_CHECK.
#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace ph::internal {

void CheckFailed(const char* condition, const char* file, int line, const char* message) {
  std::fprintf(stderr, "%s:%d: PH_CHECK failed: %s%s%s\n", file, line, condition,
               message ? ": " : "", message ? message : "");
  std::fflush(stderr);
  std::abort();
}

}  // namespace ph::internal
