// TEMPORARY scaffold, replaced by the real command.
#include "apps/commands.h"
#include <cstdio>
namespace ipack::apps {
int run_shapes(int, char**) { std::fprintf(stderr, "ipack shapes: not built yet\n"); return kExitBadInput; }
}  // namespace ipack::apps
