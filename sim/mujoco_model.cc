#include "sim/mujoco_model.h"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>

namespace ltldmp::sim {
namespace {

thread_local std::string last_warning;

// MuJoCo calls this instead of exit(); throwing out of it unwinds through MuJoCo's C frames,
// which hold no resources at the points where 2.2.2 raises errors during loading or stepping.
void ThrowingErrorHandler(const char* message) { throw MujocoError(message); }
void KeepingWarningHandler(const char* message) { last_warning = message; }

// MuJoCo's big blocks (mjData's buffer: with the pour's constraint room tens of MB, zeroed by
// mj_makeData and copied whole by mj_copyData) go on transparent huge pages: on the
// development VM a fresh 80 MB block takes 940 ms to zero with 4 KiB pages (one page fault per
// 4 KiB) and 24-600 ms with 2 MiB pages. Small blocks are aligned and padded to 64 bytes as
// MuJoCo's own mju_malloc does. All come from the C heap, so free() releases any of them, also
// blocks MuJoCo allocated (with free()-compatible memory) before these hooks were installed.
constexpr size_t kHugePage = size_t{2} << 20;
constexpr size_t kHugeFrom = size_t{4} << 20;

void* HugePageMalloc(size_t size) {
  const size_t align = size < kHugeFrom ? 64 : kHugePage;
  const size_t rounded = (std::max<size_t>(size, 1) + align - 1) / align * align;
  void* block = nullptr;
  if (posix_memalign(&block, align, rounded) != 0) return nullptr;
  // Advice only: where transparent huge pages are off this stays 4 KiB pages.
  if (align == kHugePage) madvise(block, rounded, MADV_HUGEPAGE);
  return block;
}

void HeapFree(void* block) { std::free(block); }

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowingErrorHandler;
    mju_user_warning = KeepingWarningHandler;
    mju_user_malloc = HugePageMalloc;
    mju_user_free = HeapFree;
  });
}

const std::string& LastMujocoWarning() { return last_warning; }
void ClearMujocoWarning() { last_warning.clear(); }

MjModelPtr LoadMjcfString(const std::string& mjcf, const std::string& name,
                          const std::string& directory) {
  InstallMujocoHandlers();
  // mj_loadXML reads from a virtual file system; a file name inside `directory` makes relative
  // includes and asset paths resolve there.
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string file = (directory.empty() ? std::string(".") : directory) + "/__ltldmp_generated.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(mjcf.size())) != 0) {
    throw MujocoError(name + ": MuJoCo's virtual file system rejected the generated model");
  }
  const int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  std::array<char, 1024> error{};
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(file.c_str(), vfs.get(), error.data(), static_cast<int>(error.size()));
  } catch (const MujocoError& e) {
    throw MujocoError(name + ": " + e.what());
  }
  if (model == nullptr) throw MujocoError(name + ": " + error.data());
  return MjModelPtr(model);
}

MjModelPtr LoadMjcfFile(const std::string& path) {
  InstallMujocoHandlers();
  std::array<char, 1024> error{};
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  } catch (const MujocoError& e) {
    throw MujocoError(path + ": " + e.what());
  }
  if (model == nullptr) throw MujocoError(path + ": " + error.data());
  return MjModelPtr(model);
}

MjDataPtr MakeData(const mjModel& model) {
  InstallMujocoHandlers();
  mjData* data = mj_makeData(&model);
  if (data == nullptr) throw MujocoError("MuJoCo could not allocate mjData");
  return MjDataPtr(data);
}

std::string DescribeWarnings(const mjData& data) {
  static constexpr std::array<const char*, mjNWARNING> kWhat = {
      "(near) singular inertia matrix (mjWARN_INERTIA)",
      "too many contacts (mjWARN_CONTACTFULL)",
      "too many constraints (mjWARN_CNSTRFULL)",
      "too many visual geoms (mjWARN_VGEOMFULL)",
      "bad number in qpos (mjWARN_BADQPOS)",
      "bad number in qvel (mjWARN_BADQVEL)",
      "bad number in qacc (mjWARN_BADQACC)",
      "bad number in ctrl (mjWARN_BADCTRL)"};
  std::ostringstream out;
  bool first = true;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data.warning[i].number == 0) continue;
    if (!first) out << "; ";
    first = false;
    out << kWhat[i] << ", " << data.warning[i].number << " times";
  }
  return out.str();
}

}  // namespace ltldmp::sim
