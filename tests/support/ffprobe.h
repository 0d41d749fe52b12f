#pragma once
// What ffprobe reads from a video file: the codec, pixel format, size, frame rate and the
// decoded frame count of the first video stream, and the container's duration. The test target
// must define LTLDMP_FFPROBE, the path of the ffprobe program (tests/render/CMakeLists.txt finds
// it at configure time).

#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#ifndef LTLDMP_FFPROBE
#error "LTLDMP_FFPROBE must be defined by the build"
#endif

namespace ltldmp::test {

// Fields printed by `ffprobe -count_frames` (codec_name, pix_fmt, width, height, nb_read_frames,
// r_frame_rate, duration), as text. A file ffprobe cannot read gives none of these keys.
inline std::map<std::string, std::string> ProbeVideo(const std::string& path) {
  const std::string command = std::string(LTLDMP_FFPROBE) +
                              " -v error -count_frames -select_streams v:0 -show_entries "
                              "stream=codec_name,pix_fmt,width,height,nb_read_frames,r_frame_rate"
                              " -show_entries format=duration -of default=noprint_wrappers=1 '" +
                              path + "' 2>&1";
  std::map<std::string, std::string> fields;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return fields;
  std::array<char, 512> line;
  while (std::fgets(line.data(), line.size(), pipe.get()) != nullptr) {
    std::string text(line.data());
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const size_t eq = text.find('=');
    if (eq != std::string::npos) fields[text.substr(0, eq)] = text.substr(eq + 1);
  }
  return fields;
}

}  // namespace ltldmp::test
