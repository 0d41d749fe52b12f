#include "base/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <system_error>
#include <utility>

namespace ltldmp::base {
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

[[noreturn]] void ThrowError(const std::string& what, const std::filesystem::path& path,
                             int error) {
  throw std::filesystem::filesystem_error(what, path,
                                          std::error_code(error, std::generic_category()));
}

std::filesystem::path TemporaryPathFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() / ("." + target.filename().string() + kTemporaryMarker +
                                 HostName() + "-" + std::to_string(getpid()) + "-" +
                                 std::to_string(counter++));
}

void CreateParentFolders(const std::filesystem::path& path) {
  if (path.filename().empty()) {
    ThrowError("expected a file name, got a folder path", path, EISDIR);
  }
  const std::filesystem::path folder = path.parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder);
}

// Makes a rename durable. A failure here loses nothing already written, so it is not reported.
void SyncFolder(const std::filesystem::path& path) {
  std::filesystem::path folder = path.parent_path();
  if (folder.empty()) folder = ".";
  const int fd = open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    fsync(fd);
    close(fd);
  }
}

// Flushes `temporary` to disk and renames it over `target`; removes it on failure.
void SyncAndRename(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  const int fd = open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    unlink(temporary.c_str());
    ThrowError("cannot open the temporary file", temporary, error);
  }
  // Without fsync a power loss after the rename can leave an empty file under the final name.
  const int synced = fsync(fd);
  const int sync_error = errno;
  close(fd);
  if (synced != 0) {
    unlink(temporary.c_str());
    ThrowError("cannot flush", temporary, sync_error);
  }
  if (std::rename(temporary.c_str(), target.c_str()) != 0) {
    const int error = errno;
    unlink(temporary.c_str());
    ThrowError("cannot rename the temporary file to", target, error);
  }
  SyncFolder(target);
}

}  // namespace

void WriteFileAtomically(const std::filesystem::path& path, std::string_view content) {
  CreateParentFolders(path);
  const std::filesystem::path temporary = TemporaryPathFor(path);
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) ThrowError("cannot create a temporary file", temporary, errno);
  size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = write(fd, content.data() + written, content.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      close(fd);
      unlink(temporary.c_str());
      ThrowError("cannot write", temporary, error);
    }
    written += static_cast<size_t>(n);
  }
  if (close(fd) != 0) {
    const int error = errno;
    unlink(temporary.c_str());
    ThrowError("cannot close", temporary, error);
  }
  SyncAndRename(temporary, path);
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  CreateParentFolders(target_);
  temporary_ = TemporaryPathFor(target_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) unlink(temporary_.c_str());
}

void AtomicFile::Commit() {
  SyncAndRename(temporary_, target_);
  committed_ = true;
}

bool IsTemporaryFile(const std::string& file_name, std::string* target) {
  if (file_name.size() < 2 || file_name.front() != '.') return false;
  const size_t marker = file_name.rfind(kTemporaryMarker);
  if (marker == std::string::npos || marker < 2) return false;
  if (target != nullptr) *target = file_name.substr(1, marker - 1);
  return true;
}

}  // namespace ltldmp::base
