#include "sim/data_dir.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "base/input_error.h"

namespace ltldmp::sim {
namespace {

// An address inside whatever program or shared object this file is linked into, for dladdr.
const char kAnchor = 0;

bool IsDirectory(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_directory(path, error);
}

std::filesystem::path Absolute(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path absolute = std::filesystem::absolute(path, error);
  return error ? path : absolute.lexically_normal();
}

// Follows symbolic links where the file exists; the absolute path as given where it does not.
std::filesystem::path Resolved(const std::filesystem::path& path) {
  std::error_code error;
  std::filesystem::path real = std::filesystem::canonical(path, error);
  return error ? Absolute(path) : real;
}

std::string ListOf(const std::vector<std::filesystem::path>& places) {
  std::string list;
  for (const std::filesystem::path& place : places) {
    list += (list.empty() ? "" : ", ") + place.string();
  }
  return list;
}

}  // namespace

bool IsDataDir(const std::filesystem::path& dir) {
  return IsDirectory(dir / "scenes") && IsDirectory(dir / "models");
}

std::filesystem::path FindDataDir(const char* variable_value,
                                  const std::filesystem::path& code_file) {
  if (variable_value != nullptr && variable_value[0] != '\0') {
    const std::filesystem::path dir = Absolute(variable_value);
    if (IsDataDir(dir)) return dir;
    const std::string found = !IsDirectory(dir)              ? "no such folder"
                              : !IsDirectory(dir / "scenes") ? "a folder without scenes/"
                                                             : "a folder without models/";
    throw base::InputError(std::string(kDataDirVariable) + "=" + variable_value +
                           ": expected a folder holding ltldmp's data (scenes/ and models/), got " +
                           found);
  }
  std::vector<std::filesystem::path> looked_in;
  if (!code_file.empty()) {
    // From the code's folder up to the root: the nearest install prefix or build tree wins.
    for (std::filesystem::path dir = Resolved(code_file).parent_path();; dir = dir.parent_path()) {
      const std::filesystem::path candidate = dir / kDataDirInPrefix;
      if (IsDataDir(candidate)) return candidate;
      looked_in.push_back(candidate);
      if (dir == dir.root_path() || dir.empty()) break;
    }
  }
  const std::string code = code_file.empty()
                               ? "the file of the running program is unknown"
                               : "the running code is " + Resolved(code_file).string();
  throw base::InputError(
      "ltldmp's data (scenes/ and models/) not found: " + std::string(kDataDirVariable) +
      " is not set and " + code + "; looked for " + kDataDirInPrefix +
      " holding scenes/ and models/ in " + (looked_in.empty() ? "no folder" : ListOf(looked_in)) +
      ". Install ltldmp with `cmake --install <build> --prefix <prefix>` (the data goes to "
      "<prefix>/" +
      kDataDirInPrefix + ") or set " + kDataDirVariable +
      " to a folder holding scenes/ and models/");
}

std::filesystem::path CodeFile() {
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(&kAnchor, &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0' &&
      info.dli_fname != nullptr) {
    return Resolved(info.dli_fname);
  }
  // The program itself: dladdr would report argv[0], which may be relative or a bare name
  // found on PATH; the kernel knows the real file.
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : program;
}

std::filesystem::path DataDir() { return FindDataDir(std::getenv(kDataDirVariable), CodeFile()); }

std::filesystem::path ScenesDir() { return DataDir() / "scenes"; }

std::filesystem::path ModelsDir() { return DataDir() / "models"; }

}  // namespace ltldmp::sim
