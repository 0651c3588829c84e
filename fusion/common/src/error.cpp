#include "contactfusion/common/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace contactfusion::internal {

void AbortOnDemand(const char* condition, const char* file, int line) {
  // An invariant failed: the process state is not trustworthy any more.
  std::fprintf(stderr, "contactfusion: invariant failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace contactfusion::internal
