#pragma once
// Writing a file so that a reader, or a rerun after `kill -9`, sees either no file or the
// complete one: the content goes to a temporary file in the same folder, which is renamed over
// the target (rename is atomic within a file system). A killed writer leaves only a temporary
// file, which IsTemporaryFile recognises so it can be ignored or removed. Temporary names hold
// the host and process id, so shards that write into one shared folder never collide.

#include <filesystem>
#include <string>

namespace ltldmp::experiments::runner {

// Writes `content` to `path` atomically (see above), creating missing parent folders. The data
// are flushed to disk before the rename. Throws std::filesystem::filesystem_error naming the
// path when the folder cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

// Whether `file_name` (a name, no folder) is a temporary file of WriteFileAtomically; if so and
// `target` is not null, stores the name of the file it was going to become.
bool IsTemporaryFile(const std::string& file_name, std::string* target = nullptr);

}  // namespace ltldmp::experiments::runner
