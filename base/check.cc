#include "base/check.h"

#include <cstdio>
#include <cstdlib>

namespace ltldmp::base::internal {

void DemandFailed(const char* file, int line, const char* condition, const std::string& detail) {
  std::fprintf(stderr, "ltldmp: internal error at %s:%d: check '%s' failed%s%s\n", file, line,
               condition, detail.empty() ? "" : ": ", detail.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace ltldmp::base::internal
