#include "geometry/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <system_error>
#include <sys/stat.h>
#include <unistd.h>

namespace ipack::geometry {
namespace {

Error io_error(const std::string& path, const std::string& what) {
  return make_error(ErrorKind::kIo, path + ": " + what);
}

const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a named pipe (FIFO)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The checks shared by the path (before opening) and the descriptor (after).
Status check_stat(const std::string& path, const struct stat& st, std::uint64_t max_bytes, const char* noun) {
  if (!S_ISREG(st.st_mode))
    return io_error(path, std::string("is ") + file_type_name(st.st_mode) + ", not a regular file (a " + noun +
                              " must be a regular file)");
  if (std::uint64_t(st.st_size) > max_bytes)
    return io_error(path, "is " + describe_bytes(std::uint64_t(st.st_size)) + ", more than the " +
                              describe_bytes(max_bytes) + " limit for a " + noun);
  return Ok{};
}

Error open_error(const std::string& path, int error) {
  if (error == ENOENT) return io_error(path, "cannot open file (does not exist)");
  return io_error(path, std::string("cannot open file (") + std::strerror(error) + ")");
}

// A hidden name in the target's directory (so the rename stays on one file
// system), unique per process and call.
std::string temp_path_for(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  std::string name = ".";
  name += p.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '_';
  name += std::to_string(counter++);
  return (p.parent_path() / name).string();
}

/// Closes a descriptor on scope exit.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string describe_bytes(std::uint64_t bytes) {
  const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double value = double(bytes) / 1024.0;
  int unit = 0;
  while (value >= 1024.0 && unit < 3) value /= 1024.0, ++unit;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g %s", value, units[unit]);
  return buf;
}

Status check_input_file(const std::string& path, std::uint64_t max_bytes, const char* noun) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return open_error(path, errno);
  if (Status s = check_stat(path, st, max_bytes, noun); !s) return s;
  if (::access(path.c_str(), R_OK) != 0) return open_error(path, errno);
  return Ok{};
}

Result<std::string> read_input_file(const std::string& path, std::uint64_t max_bytes, const char* noun) {
  // stat first: opening a device can have effects (a tape rewinds), a pipe need not be opened at all.
  if (Status s = check_input_file(path, max_bytes, noun); !s) return s.error();
  FileDescriptor file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (file.fd < 0) return open_error(path, errno);
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) return io_error(path, std::string("cannot stat file (") + std::strerror(errno) + ")");
  if (Status s = check_stat(path, st, max_bytes, noun); !s) return s.error();
  // Reads what the size promised; a file that grows meanwhile is read as it was.
  std::string data(std::size_t(st.st_size), '\0');
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::read(file.fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return io_error(path, std::string("read error (") + std::strerror(errno) + ")");
    if (n == 0) break;  // shrank since fstat
    done += std::size_t(n);
  }
  data.resize(done);
  return data;
}

Status replace_file_atomically(const std::string& path, const std::function<Status(const std::string&)>& write) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return io_error(path, "is a directory");
  const std::string tmp = temp_path_for(path);
  if (Status s = write(tmp); !s) {
    std::remove(tmp.c_str());
    return s;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return io_error(path, "cannot rename temporary file: " + ec.message());
  }
  return Ok{};
}

Status write_file_atomically(const std::string& path, const std::string& bytes) {
  return replace_file_atomically(path, [&](const std::string& tmp) -> Status {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) return io_error(path, std::string("cannot create file (") + std::strerror(errno) + ")");
    const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!wrote || !closed) return io_error(path, "write failed (disk full?)");
    return Ok{};
  });
}

}  // namespace ipack::geometry
