#include "geometry/file_io.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

using namespace ipack;
using namespace ipack::geometry;
namespace fs = std::filesystem;

TEST_CASE("input files: a named pipe, a device or a directory is refused at once", "[file_io]") {
  const test::TempDir dir("file_io_special");
  const std::string fifo = dir.file("pipe.off");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // Opening a FIFO for reading blocks until a writer comes: this must return instead.
  Result<std::string> piped = read_input_file(fifo, 1000, "mesh file");
  REQUIRE_FALSE(piped.ok());
  CHECK(piped.error().kind == ErrorKind::kIo);
  CHECK(piped.error().message.find(fifo) == 0);
  CHECK(piped.error().message.find("named pipe") != std::string::npos);
  CHECK(piped.error().message.find("regular file") != std::string::npos);

  Result<std::string> device = read_input_file("/dev/zero", 1000, "layout file");
  REQUIRE_FALSE(device.ok());
  CHECK(device.error().message.find("character device") != std::string::npos);

  Result<std::string> directory = read_input_file(dir.path.string(), 1000, "scene file");
  REQUIRE_FALSE(directory.ok());
  CHECK(directory.error().message.find("directory") != std::string::npos);

  Status checked = check_input_file(fifo, 1000, "3MF file");
  REQUIRE_FALSE(checked.ok());
  CHECK(checked.error().kind == ErrorKind::kIo);

  Result<std::string> missing = read_input_file(dir.file("nope.off"), 1000, "mesh file");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().message.find("does not exist") != std::string::npos);
}

TEST_CASE("input files: the size cap is checked before reading and named in the error", "[file_io]") {
  const test::TempDir dir("file_io_cap");
  const std::string path = dir.write("eleven.off", "01234567890");
  Result<std::string> within = read_input_file(path, 11, "mesh file");
  REQUIRE(within.ok());
  CHECK(*within == "01234567890");
  Result<std::string> over = read_input_file(path, 10, "mesh file");
  REQUIRE_FALSE(over.ok());
  CHECK(over.error().kind == ErrorKind::kIo);
  CHECK(over.error().message.find("11 bytes") != std::string::npos);
  CHECK(over.error().message.find("10 bytes limit for a mesh file") != std::string::npos);
  CHECK(describe_bytes(kMaxMeshFileBytes) == "2 GiB");
  CHECK(describe_bytes(kMaxJsonFileBytes) == "256 MiB");
}

TEST_CASE("atomic writes replace the target and leave no temporary file on failure", "[file_io]") {
  const test::TempDir dir("file_io_write");
  const std::string path = dir.file("out.txt");
  REQUIRE(write_file_atomically(path, "first").ok());
  REQUIRE(write_file_atomically(path, "second").ok());
  CHECK(test::read_text(path) == "second");
  Status failed = replace_file_atomically(path, [](const std::string& tmp) -> Status {
    std::ofstream(tmp) << "half";
    return make_error(ErrorKind::kIo, "writer gave up");
  });
  CHECK_FALSE(failed.ok());
  CHECK(test::read_text(path) == "second");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path)) files += entry.is_regular_file();
  CHECK(files == 1);
  CHECK_FALSE(write_file_atomically(dir.path.string(), "x").ok());
}
