#pragma once
// Shared by the libFuzzer harnesses (tests/fuzz/README.md): the readers take
// file paths, so each input is written to one scratch file per process and the
// reader is called on that path, exactly as the CLI calls it.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace ipack::fuzz {

/// A scratch directory for this process: /dev/shm when writable (no disk
/// traffic at thousands of inputs a second), else the system temp directory.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path base = fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0 ? fs::path("/dev/shm")
                                                                                        : fs::temp_directory_path();
    fs::path d = base / ("ipack_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {  // libFuzzer ends a clean run with exit(); a crash leaves the file for inspection
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

/// Writes the input to `<scratch>/<name>` (same name on every call) and
/// returns that path. Aborts if the scratch file cannot be written: a fuzzer
/// that silently reads nothing would report a clean run.
inline std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (scratch_dir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

/// The oracle every harness shares besides the sanitizers: an error message
/// must name the file it is about (README: "names the file and the defect").
inline void require_names_file(const std::string& message, const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (message.find(name) == std::string::npos) {
    std::fprintf(stderr, "error message does not name the file %s: %s\n", name.c_str(), message.c_str());
    std::abort();
  }
}

}  // namespace ipack::fuzz
