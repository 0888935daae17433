// libFuzzer harness of engine/layout_io.h read_layout (ipack.layout/1 JSON).
// The oracle: a layout that reads back has finite poses (the reader promises
// it) and writes back; errors name the file.

#include "engine/layout_io.h"
#include "fuzz_file.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ipack::fuzz::write_input("input.json", data, size);
  const ipack::Result<ipack::engine::Layout> layout = ipack::engine::read_layout(path);
  if (!layout.ok()) {
    ipack::fuzz::require_names_file(layout.error().message, path);
    return 0;
  }
  for (const ipack::engine::LayoutItem& item : layout->items)
    if (!item.pose.rotation.allFinite() || !item.pose.translation.allFinite()) std::abort();
  // What was read must be writable again (the writer refuses non-finite values).
  if (!ipack::engine::write_layout(path, *layout).ok()) std::abort();
  return 0;
}
