#pragma once
// MP4 (H.264, yuv420p, playable everywhere) videos of simulated runs, encoded by the ffmpeg
// program fed raw RGB frames through a pipe. The file appears under its final name only when
// Close() succeeds; until then it is written under a temporary name in the same directory,
// which is removed if the writer is destroyed without Close() or encoding fails.
// FrameClock decouples the video frame rate from the physics time step.

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/atomic_file.h"
#include "base/input_error.h"

namespace ltldmp::render {

struct Frame;

struct VideoOptions {
  /// Frame size in pixels; both even (yuv420p stores colour at half resolution), >= 2.
  int width = 640;
  int height = 480;
  /// Frames per second of the video, in (0, 240].
  double fps = 30.0;
  /// x264 constant rate factor in [0, 51]; lower is better quality and larger files.
  int crf = 23;
  enum class Speed { kUltrafast, kVeryfast, kMedium };
  /// x264 preset: encode time against file size at equal quality.
  Speed speed = Speed::kVeryfast;
  /// Program to run; empty: the ffmpeg found at configure time (LTLDMP_FFMPEG).
  std::string ffmpeg;

  /// Throws base::InputError naming the bad field ("VideoOptions.width: ...").
  void Validate() const;
};

/// Writes one MP4 file. Not copyable. Usage: construct, AddFrame() per frame, Close().
class VideoWriter {
 public:
  /// Starts ffmpeg writing to a temporary file beside `path`. Throws base::InputError for
  /// bad options, std::runtime_error naming `path` if its directory is not writable or ffmpeg
  /// cannot be started.
  VideoWriter(const std::string& path, VideoOptions options);
  /// Without a successful Close(): stops ffmpeg and removes the temporary file.
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Appends one frame: width * height * 3 bytes RGB, rows top to bottom. Throws
  /// base::InputError for a wrong size, std::runtime_error (with ffmpeg's error output)
  /// if ffmpeg has stopped.
  void AddFrame(const std::vector<uint8_t>& rgb);
  void AddFrame(const Frame& frame);

  /// Finishes encoding and renames the file to its final name. Throws std::runtime_error with
  /// the exit status and ffmpeg's error output if encoding failed, or if no frame was added.
  void Close();

  int frames_written() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  void Abort();
  std::string FfmpegErrors();

  std::string path_;
  std::unique_ptr<base::AtomicFile> output_;  // ffmpeg writes its temporary file
  VideoOptions options_;
  pid_t child_ = -1;
  int stdin_fd_ = -1;
  int stderr_fd_ = -1;  // An unlinked temporary file that collects ffmpeg's stderr.
  int frames_ = 0;
  bool closed_ = false;
};

/// Says when to grab video frames from a simulation whose step differs from the frame period.
/// Frame k shows sim time k / fps. Call FramesDue(t) after each physics step with the sim time
/// t reached: it returns how many frames became due (0 if the step was shorter than a frame
/// period, more than 1 if it was longer; emit the current image that many times), so a run of
/// duration T gives floor(T * fps) + 1 frames whatever the step.
class FrameClock {
 public:
  /// `fps` > 0; throws base::InputError otherwise.
  explicit FrameClock(double fps);
  int FramesDue(double sim_time_s);
  /// Sim time of the next frame to grab.
  double next_frame_time_s() const;
  int frames_emitted() const { return emitted_; }

 private:
  double fps_;
  int emitted_ = 0;
};

/// Sim times of the frames of a `duration_s` long video at `fps`: k / fps for every k with
/// k / fps < duration_s, i.e. round(duration_s * fps) frames (150 for 5 s at 30 fps). Throws
/// base::InputError for fps <= 0 or a negative duration.
std::vector<double> FrameTimes(double duration_s, double fps);

}  // namespace ltldmp::render
