#pragma once
// Saving and loading a trained Mlp as a text file (format "ltldmp-mlp 1", specified in
// learn/nn/README.md): a magic line, the shape, then every layer's W row by row and b, each
// number with 17 significant digits so that a load reproduces the parameters, and hence the
// outputs, bit for bit. Saving is atomic: the text goes to a temporary file in the target's
// folder, which is then renamed over the target, so a reader never sees half a file.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "base/input_error.h"
#include "learn/nn/mlp.h"

namespace ltldmp::learn::nn {

// A network file that cannot be read, written or parsed. what() reads
//   "<path>:<line>: <reason>"   (e.g. "net.txt:7: expected 2 numbers in row 1 of ...")
//   "<path>: <reason>"          when no line applies (cannot open, cannot rename, ...).
// An input error: the path or the file is the user's to fix.
class MlpFileError : public base::InputError {
 public:
  // `line` is 1-based; 0 means no line.
  MlpFileError(const std::string& path, int line, const std::string& reason);
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  int line_;
  std::string reason_;
};

// The file contents for `mlp` (format "ltldmp-mlp 1").
std::string MlpToText(const Mlp& mlp);

// Parses file contents; `source_name` (a path or e.g. "<memory>") names the source in error
// messages. Throws MlpFileError with the 1-based line number on a wrong magic line or
// version, a malformed, missing or extra line, a number that does not parse or is not
// finite, a bad shape, or text after the final "end" line (which guards against truncation).
Mlp MlpFromText(std::string_view text, const std::string& source_name);

// Writes `mlp` to `path` atomically (base::WriteFileAtomically: temporary file in the same
// folder, flushed with fsync, then renamed over `path`), creating missing parent folders. An
// existing file is replaced. Throws MlpFileError naming the path and the system's reason if
// the folder cannot be created or written, or any write or the rename fails; the temporary
// file is removed and `path` is left as it was.
void SaveMlp(const Mlp& mlp, const std::filesystem::path& path);

// Reads a network written by SaveMlp. Throws MlpFileError naming the path (and the line, for
// parse errors) if the file cannot be opened or read, or as MlpFromText.
Mlp LoadMlp(const std::filesystem::path& path);

}  // namespace ltldmp::learn::nn
