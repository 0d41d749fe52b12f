#include "experiments/runner/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <system_error>

namespace ltldmp::experiments::runner {
namespace {

constexpr char kTemporaryMarker[] = ".tmp-";

// Letters and digits only, so the marker can never appear inside it.
std::string HostName() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof(buffer) - 1) != 0) return "host";
  std::string name;
  for (const char* c = buffer; *c != '\0'; ++c) {
    if ((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9')) {
      name += *c;
    }
  }
  return name.empty() ? "host" : name;
}

[[noreturn]] void ThrowErrno(const std::string& what, const std::filesystem::path& path) {
  throw std::filesystem::filesystem_error(what, path,
                                          std::error_code(errno, std::generic_category()));
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  static std::atomic<unsigned> counter{0};  // threads of one process write different files
  const std::filesystem::path folder = path.parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder);
  const std::filesystem::path temporary =
      folder / ("." + path.filename().string() + kTemporaryMarker + HostName() + "-" +
                std::to_string(getpid()) + "-" + std::to_string(counter++));

  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) ThrowErrno("cannot create a temporary file", temporary);
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = errno;
      close(fd);
      unlink(temporary.c_str());
      errno = error;
      ThrowErrno("cannot write", temporary);
    }
    written += static_cast<size_t>(n);
  }
  // Without fsync a power loss after the rename can leave an empty file under the final name;
  // one fsync per result file costs nothing next to a run.
  const int synced = fsync(fd);
  const int sync_error = errno;
  const int closed = close(fd);
  if (synced != 0 || closed != 0) {
    const int error = synced != 0 ? sync_error : errno;
    unlink(temporary.c_str());
    errno = error;
    ThrowErrno("cannot flush", temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    unlink(temporary.c_str());
    errno = error;
    ThrowErrno("cannot rename the temporary file to", path);
  }
}

bool IsTemporaryFile(const std::string& file_name, std::string* target) {
  if (file_name.size() < 2 || file_name.front() != '.') return false;
  const size_t marker = file_name.rfind(kTemporaryMarker);
  if (marker == std::string::npos || marker < 2) return false;
  if (target != nullptr) *target = file_name.substr(1, marker - 1);
  return true;
}

}  // namespace ltldmp::experiments::runner
