// TEMPORARY scaffold, replaced by the real command.
#include "apps/commands.h"
#include <cstdio>
namespace ipack::apps {
int run_info(int, char**) { std::fprintf(stderr, "ipack info: not built yet\n"); return kExitBadInput; }
}  // namespace ipack::apps
