#include "render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/format_number.h"
#include "base/input_error.h"
#include "render/renderer.h"

#ifndef LTLDMP_FFMPEG
#error "LTLDMP_FFMPEG (path of the ffmpeg program) must be defined by the build"
#endif

namespace ltldmp::render {
namespace {

void Require(bool ok, const std::string& field, const std::string& expected,
             const std::string& got) {
  if (!ok) {
    throw base::InputError("VideoOptions." + field + ": expected " + expected + ", got " + got);
  }
}

// Numbers in ffmpeg's arguments: a '.' decimal point whatever this process's locale is.
std::string FormatNumber(double value) { return base::FormatSignificant(value, 10); }

const char* PresetName(VideoOptions::Speed speed) {
  switch (speed) {
    case VideoOptions::Speed::kUltrafast:
      return "ultrafast";
    case VideoOptions::Speed::kVeryfast:
      return "veryfast";
    case VideoOptions::Speed::kMedium:
      return "medium";
  }
  return "veryfast";
}

std::string Errno(int error) { return std::strerror(error); }

// Writes all of `size` bytes to a pipe. SIGPIPE is blocked meanwhile so that a dead ffmpeg gives
// EPIPE (reported with its stderr) instead of killing the process; a SIGPIPE raised by our
// write is consumed before unblocking.
int WriteAll(int fd, const uint8_t* data, size_t size) {
  sigset_t pipe_set;
  sigset_t old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  int error = 0;
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  if (error == EPIPE && !sigismember(&old_set, SIGPIPE)) {
    const struct timespec zero = {0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return error;
}

// ffmpeg's command line: raw RGB frames on stdin to an H.264 MP4 at `temp_path`.
std::vector<std::string> FfmpegArguments(const std::string& ffmpeg, const VideoOptions& options,
                                         const std::string& temp_path) {
  const std::string size = std::to_string(options.width) + "x" + std::to_string(options.height);
  return {ffmpeg,
          "-hide_banner",
          "-nostats",
          "-loglevel",
          "error",
          "-y",
          "-f",
          "rawvideo",
          "-pix_fmt",
          "rgb24",
          "-s",
          size,
          "-r",
          FormatNumber(options.fps),
          "-i",
          "-",
          "-an",
          "-c:v",
          "libx264",
          "-preset",
          PresetName(options.speed),
          "-crf",
          std::to_string(options.crf),
          "-pix_fmt",
          "yuv420p",
          "-movflags",
          "+faststart",
          "-f",
          "mp4",
          temp_path};
}

// The errno a failed exec reported on the status pipe; empty when the exec succeeded (the pipe
// closed on exec without data). Closes `fd`.
std::optional<int> ReadExecError(int fd) {
  int exec_error = 0;
  ssize_t n;
  do {
    n = ::read(fd, &exec_error, sizeof(exec_error));
  } while (n < 0 && errno == EINTR);
  ::close(fd);
  if (n == static_cast<ssize_t>(sizeof(exec_error))) return exec_error;
  return std::nullopt;
}

}  // namespace

void VideoOptions::Validate() const {
  Require(width >= 2 && width % 2 == 0, "width",
          "an even number >= 2 (yuv420p halves the colour resolution)", std::to_string(width));
  Require(height >= 2 && height % 2 == 0, "height",
          "an even number >= 2 (yuv420p halves the colour resolution)", std::to_string(height));
  Require(std::isfinite(fps) && fps > 0.0 && fps <= 240.0, "fps", "a frame rate in (0, 240]",
          FormatNumber(fps));
  Require(crf >= 0 && crf <= 51, "crf", "an x264 rate factor in [0, 51]", std::to_string(crf));
}

VideoWriter::VideoWriter(const std::string& path, VideoOptions options)
    : path_(path), options_(std::move(options)) {
  options_.Validate();
  if (path_.empty()) throw base::InputError("VideoWriter: expected an output path, got \"\"");
  const std::string ffmpeg = options_.ffmpeg.empty() ? LTLDMP_FFMPEG : options_.ffmpeg;
  // ffmpeg writes the temporary file of an AtomicFile; Close() renames it over `path`.
  try {
    output_ = std::make_unique<base::AtomicFile>(path_);
  } catch (const std::filesystem::filesystem_error& error) {
    throw std::runtime_error("VideoWriter: cannot write '" + path_ +
                             "': " + error.code().message() + " (" + error.path1().string() + ")");
  }
  const std::string temp_path = output_->temporary_path().string();
  // Creating the temporary file ourselves finds an unwritable destination before ffmpeg runs.
  const int probe = ::open(temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (probe < 0) {
    const int error = errno;
    output_.reset();
    throw std::runtime_error("VideoWriter: cannot write '" + path_ + "' (creating '" + temp_path +
                             "': " + Errno(error) + ")");
  }
  ::close(probe);

  char stderr_template[] = "/tmp/ltldmp-ffmpeg-stderr-XXXXXX";
  stderr_fd_ = ::mkostemp(stderr_template, O_CLOEXEC);
  if (stderr_fd_ < 0) {
    const int error = errno;
    output_.reset();
    throw std::runtime_error("VideoWriter(" + path_ +
                             "): cannot create a file for ffmpeg's "
                             "messages in /tmp: " +
                             Errno(error));
  }
  ::unlink(stderr_template);

  const std::vector<std::string> args = FfmpegArguments(ffmpeg, options_, temp_path);
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);

  int input[2];
  int exec_status[2];  // The child reports a failed exec's errno here; CLOEXEC closes it on
                       // success.
  if (::pipe2(input, O_CLOEXEC) != 0) {
    const int error = errno;
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ + "): pipe failed: " + Errno(error));
  }
  if (::pipe2(exec_status, O_CLOEXEC) != 0) {
    const int error = errno;
    ::close(input[0]);
    ::close(input[1]);
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ + "): pipe failed: " + Errno(error));
  }
  const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  child_ = ::fork();
  if (child_ == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::dup2(input[0], STDIN_FILENO);
    if (devnull >= 0) ::dup2(devnull, STDOUT_FILENO);
    ::dup2(stderr_fd_, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    const int error = errno;
    ssize_t ignored = ::write(exec_status[1], &error, sizeof(error));
    (void)ignored;
    ::_exit(127);
  }
  const int fork_error = errno;
  if (devnull >= 0) ::close(devnull);
  ::close(input[0]);
  ::close(exec_status[1]);
  stdin_fd_ = input[1];
  if (child_ < 0) {
    ::close(exec_status[0]);
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ + "): fork failed: " + Errno(fork_error));
  }
  if (const std::optional<int> exec_error = ReadExecError(exec_status[0])) {
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ + "): cannot run ffmpeg '" + ffmpeg +
                             "': " + Errno(*exec_error));
  }
}

VideoWriter::~VideoWriter() {
  if (!closed_) Abort();
}

void VideoWriter::AddFrame(const std::vector<uint8_t>& rgb) {
  if (closed_ || stdin_fd_ < 0) {
    throw std::runtime_error("VideoWriter(" + path_ + ")::AddFrame: the writer is closed");
  }
  const size_t expected =
      static_cast<size_t>(options_.width) * static_cast<size_t>(options_.height) * 3;
  if (rgb.size() != expected) {
    throw base::InputError("VideoWriter(" + path_ + ")::AddFrame: expected " +
                           std::to_string(expected) + " bytes (" + std::to_string(options_.width) +
                           "x" + std::to_string(options_.height) + " RGB), got " +
                           std::to_string(rgb.size()));
  }
  const int error = WriteAll(stdin_fd_, rgb.data(), rgb.size());
  if (error != 0) {
    ::close(stdin_fd_);
    stdin_fd_ = -1;
    int status = 0;
    ::waitpid(child_, &status, 0);
    child_ = -1;
    const std::string messages = FfmpegErrors();
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ +
                             "): ffmpeg stopped accepting frames at "
                             "frame " +
                             std::to_string(frames_) + " (" + Errno(error) +
                             "); ffmpeg said: " + (messages.empty() ? "(nothing)" : messages));
  }
  ++frames_;
}

void VideoWriter::AddFrame(const Frame& frame) {
  if (frame.width != options_.width || frame.height != options_.height) {
    throw base::InputError("VideoWriter(" + path_ + ")::AddFrame: expected a " +
                           std::to_string(options_.width) + "x" + std::to_string(options_.height) +
                           " frame, got " + std::to_string(frame.width) + "x" +
                           std::to_string(frame.height));
  }
  AddFrame(frame.rgb);
}

void VideoWriter::Close() {
  if (closed_) return;
  if (frames_ == 0) {
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ +
                             ")::Close: no frames were added; "
                             "expected at least one");
  }
  ::close(stdin_fd_);
  stdin_fd_ = -1;
  int status = 0;
  pid_t waited;
  do {
    waited = ::waitpid(child_, &status, 0);
  } while (waited < 0 && errno == EINTR);
  child_ = -1;
  const bool ok = waited > 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    std::string how = "ended abnormally";
    if (WIFEXITED(status)) how = "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) how = "was killed by signal " + std::to_string(WTERMSIG(status));
    const std::string messages = FfmpegErrors();
    Abort();
    throw std::runtime_error("VideoWriter(" + path_ + "): ffmpeg " + how +
                             "; ffmpeg said: " + (messages.empty() ? "(nothing)" : messages));
  }
  try {
    output_->Commit();
  } catch (const std::filesystem::filesystem_error& error) {
    Abort();
    throw std::runtime_error("VideoWriter: cannot write '" + path_ +
                             "': " + error.code().message() + " (" + error.path1().string() + ")");
  }
  if (stderr_fd_ >= 0) ::close(stderr_fd_);
  stderr_fd_ = -1;
  closed_ = true;
}

void VideoWriter::Abort() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
  if (child_ > 0) {
    ::kill(child_, SIGKILL);
    int status = 0;
    while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  child_ = -1;
  if (stderr_fd_ >= 0) ::close(stderr_fd_);
  stderr_fd_ = -1;
  output_.reset();  // removes the temporary file unless it was committed
  closed_ = true;
}

std::string VideoWriter::FfmpegErrors() {
  if (stderr_fd_ < 0) return "";
  std::string text;
  char buffer[4096];
  ::lseek(stderr_fd_, 0, SEEK_SET);
  ssize_t n;
  while ((n = ::read(stderr_fd_, buffer, sizeof(buffer))) > 0) {
    text.append(buffer, static_cast<size_t>(n));
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  constexpr size_t kMax = 2000;
  if (text.size() > kMax) text = "..." + text.substr(text.size() - kMax);
  return text;
}

FrameClock::FrameClock(double fps) : fps_(fps) {
  if (!(std::isfinite(fps) && fps > 0.0)) {
    throw base::InputError("FrameClock: expected fps > 0, got " + FormatNumber(fps));
  }
}

int FrameClock::FramesDue(double sim_time_s) {
  // Frame k is due once sim time reaches k / fps; the tolerance absorbs the rounding of
  // accumulated time steps (0.002 * 500 != 1.0 exactly).
  const double tolerance = 1e-9 * (1.0 + std::fabs(sim_time_s));
  const double due = std::floor((sim_time_s + tolerance) * fps_) + 1.0;
  if (due <= emitted_) return 0;
  const int count = static_cast<int>(due) - emitted_;
  emitted_ += count;
  return count;
}

double FrameClock::next_frame_time_s() const { return emitted_ / fps_; }

std::vector<double> FrameTimes(double duration_s, double fps) {
  if (!(std::isfinite(fps) && fps > 0.0)) {
    throw base::InputError("FrameTimes: expected fps > 0, got " + FormatNumber(fps));
  }
  if (!(std::isfinite(duration_s) && duration_s >= 0.0)) {
    throw base::InputError("FrameTimes: expected a duration >= 0 s, got " +
                           FormatNumber(duration_s));
  }
  const int count = static_cast<int>(std::ceil(duration_s * fps - 1e-9));
  std::vector<double> times;
  times.reserve(static_cast<size_t>(std::max(count, 0)));
  for (int k = 0; k < count; ++k) times.push_back(k / fps);
  return times;
}

}  // namespace ltldmp::render
