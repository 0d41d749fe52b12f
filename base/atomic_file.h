#pragma once
// Writing a file so that a reader, or a rerun after `kill -9`, sees either no file or the
// complete one: the content goes to a temporary file in the same folder, which is renamed over
// the target (rename is atomic within a file system). A killed writer leaves only a temporary
// file, which IsTemporaryFile recognises so it can be ignored or removed. Temporary names hold
// the host and process id and a counter, so processes on several machines that write into one
// shared folder, and threads of one process, never collide.

#include <filesystem>
#include <string>
#include <string_view>

namespace ltldmp::base {

// Writes `content` to `path` atomically (see above), creating missing parent folders. The data
// and the rename are flushed to disk (fsync) before it returns. Throws
// std::filesystem::filesystem_error naming the path and the system's reason on failure; the
// target is then unchanged and no temporary file is left.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

// For writers that produce the file themselves (an encoder library, an external program): they
// write to temporary_path(), then Commit() flushes it and renames it over the target. If the
// object is destroyed without a successful Commit (an exception, an early return), the
// temporary file is removed and the target is left as it was.
class AtomicFile {
 public:
  // Chooses the temporary name beside `target` and creates missing parent folders; it creates
  // no file.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary_path() const { return temporary_; }

  // Flushes the temporary file to disk, renames it over the target and flushes the folder.
  // Throws std::filesystem::filesystem_error (the temporary file is then removed).
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

// Whether `file_name` (a name, no folder) is a temporary file of this module; if so and
// `target` is not null, stores the name of the file it was going to become.
bool IsTemporaryFile(const std::string& file_name, std::string* target = nullptr);

}  // namespace ltldmp::base
