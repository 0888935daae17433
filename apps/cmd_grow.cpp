// TEMPORARY scaffold, replaced by the real command.
#include "apps/commands.h"
#include <cstdio>
namespace ipack::apps {
int run_grow(int, char**) { std::fprintf(stderr, "ipack grow: not built yet\n"); return kExitBadInput; }
}  // namespace ipack::apps
