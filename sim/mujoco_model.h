#pragma once
// Owning handles for MuJoCo's model and data, loading MJCF from a string (generated models never
// touch the disk), and turning MuJoCo's errors and warnings into exceptions and readable text.
// Every part of ltldmp that talks to MuJoCo goes through here, so the error handlers are
// installed once and the same way.

#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace ltldmp::sim {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Thrown for MuJoCo errors: a model that does not compile, or mju_error during a step.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs handlers so that mju_error throws MujocoError (instead of exiting the process) and
/// mju_warning text is kept for LastMujocoWarning(); MuJoCo's blocks of 4 MB and more (mjData
/// buffers) are put on transparent huge pages, which makes zeroing them many times faster.
/// Idempotent; called by every loader.
void InstallMujocoHandlers();

/// The text of the most recent mju_warning on this thread, "" if none; ClearMujocoWarning resets.
const std::string& LastMujocoWarning();
void ClearMujocoWarning();

/// Compiles MJCF text. `name` is used in messages (e.g. "scene pour"). Files the text includes
/// are resolved relative to `directory` when it is non-empty.
/// Throws MujocoError("<name>: <MuJoCo's message>") if MuJoCo rejects the model.
MjModelPtr LoadMjcfString(const std::string& mjcf, const std::string& name,
                          const std::string& directory = "");

/// Compiles an MJCF file. Throws MujocoError("<path>: <MuJoCo's message>").
MjModelPtr LoadMjcfFile(const std::string& path);

/// New mjData for a model (throws MujocoError if MuJoCo cannot allocate it).
MjDataPtr MakeData(const mjModel& model);

/// "" if no warning counter of `data` is set, else e.g. "too many contacts (mjWARN_CONTACTFULL,
/// 3 times)"; joined with "; " if several are set.
std::string DescribeWarnings(const mjData& data);

}  // namespace ltldmp::sim
