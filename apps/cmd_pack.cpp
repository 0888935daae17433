// TEMPORARY scaffold, replaced by the real command.
#include "apps/commands.h"
#include <cstdio>
namespace ipack::apps {
int run_pack(int, char**) { std::fprintf(stderr, "ipack pack: not built yet\n"); return kExitBadInput; }
}  // namespace ipack::apps
