// TEMPORARY scaffold, replaced by the real command.
#include "apps/commands.h"
#include <cstdio>
namespace ipack::apps {
int run_simplify(int, char**) { std::fprintf(stderr, "ipack simplify: not built yet\n"); return kExitBadInput; }
}  // namespace ipack::apps
