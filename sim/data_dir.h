#pragma once
// Where ltldmp finds the data it reads at run time: the scenes' MJCF parts and YAML files
// (scenes/) and the PR-2's URDF (models/pr2/pr2.urdf). No path is compiled in: the folder is
// found from where the running program or shared object sits, so an installed ltldmp can be
// moved as a whole (docs/install.md).
//
// Layout: `cmake --install build --prefix P` puts the data into P/share/ltldmp, the program
// into P/bin and the Python package into P/lib/python3.<minor>/dist-packages; the build tree
// has links <build>/share/ltldmp/{scenes,models} to the source folders (sim/CMakeLists.txt),
// so a program, test or Python extension in the build tree finds the same way the data of the
// checkout it was built from, with nothing installed.

#include <filesystem>

namespace ltldmp::sim {

/// The environment variable that names the data folder ahead of every other place.
inline constexpr const char* kDataDirVariable = "LTLDMP_DATA_DIR";

/// The data folder relative to an install prefix (and to the build tree).
inline constexpr const char* kDataDirInPrefix = "share/ltldmp";

/// ltldmp's data folder, the one that holds scenes/ and models/, as an absolute path. The first
/// of these wins:
///  1. $LTLDMP_DATA_DIR when set and not empty. It must hold scenes/ and models/; if it does
///     not, that is an error (a wrong override is reported, never silently passed over).
///  2. share/ltldmp holding scenes/ and models/ in the nearest folder above the file of the
///     code that runs (CodeFile()): the program P/bin/ltldmp and the extension
///     P/lib/python3.11/dist-packages/ltldmp/_ltldmp*.so both find P/share/ltldmp, and a
///     program, test or extension anywhere in a build tree finds <build>/share/ltldmp.
/// Looked up on every call (a few stat calls; scenes are built far less often than that
/// costs), so a changed $LTLDMP_DATA_DIR takes effect at once.
/// Throws base::InputError naming every place looked in when none holds the data, or naming
/// the variable and its value when $LTLDMP_DATA_DIR is wrong.
std::filesystem::path DataDir();

/// DataDir() / "scenes": <task>.xml (the scene's static MJCF) and <task>.yaml (its settings).
std::filesystem::path ScenesDir();

/// DataDir() / "models": pr2/pr2.urdf.
std::filesystem::path ModelsDir();

/// The lookup of DataDir with its two inputs given, so tests can set them: `variable_value`,
/// the value of $LTLDMP_DATA_DIR (nullptr when unset), and `code_file`, the program or shared
/// object whose folders are searched (empty: none, only the variable is tried). A relative
/// `variable_value` is taken from the current folder. Returns an absolute path; throws as
/// DataDir.
std::filesystem::path FindDataDir(const char* variable_value,
                                  const std::filesystem::path& code_file);

/// Whether `dir` holds the folders scenes/ and models/.
bool IsDataDir(const std::filesystem::path& dir);

/// The file of the program or shared object this code is linked into, as an absolute path:
/// for a program (ltldmp, a test) the kernel's /proc/self/exe, for a shared object (the Python
/// extension) its path as the dynamic loader has it (dladdr), made absolute. Symbolic links
/// are resolved, so a program reached through a link finds the data beside its real file.
/// Empty if neither can be read.
std::filesystem::path CodeFile();

}  // namespace ltldmp::sim
