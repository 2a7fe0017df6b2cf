// H.264 MP4 through ffmpeg: raw RGB24 frames are piped to
//   ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - -c:v libx264 -pix_fmt yuv420p FILE
// (DEPENDENCIES.md). SIGPIPE is ignored so a dying ffmpeg is an error, not a killed process; its exit
// status is checked; the MP4 is written under a temporary name and renamed when ffmpeg succeeded.
#pragma once

#include "core/atomic_file.h"
#include "render/image.h"

#include <filesystem>
#include <optional>
#include <string>

namespace tubule {

// The ffmpeg executable: $TUBULE_FFMPEG if set, else `ffmpeg` on PATH; "" if not found.
std::string find_ffmpeg();

// Throws InputError before anything is started when ffmpeg is missing or the size is odd (yuv420p
// needs even width and height).
void check_video_possible(int width, int height);

// Throws InputError naming `path` when the video cannot be written there: it is a directory, or its
// directory does not exist. Checked before any frame is rendered.
void check_video_path(const std::filesystem::path& path);

class VideoWriter {
 public:
  VideoWriter(const std::filesystem::path& path, int width, int height, double fps);
  ~VideoWriter();  // abandons an unfinished video (kills ffmpeg, removes the temporary file)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void add(const RgbImage& frame);  // throws if ffmpeg has stopped
  void finish();                    // waits for ffmpeg; throws with its message if it failed

 private:
  std::filesystem::path path_, temp_, log_;
  std::optional<TemporaryFileGuard> temp_guard_, log_guard_;  // removed if a signal ends the process
  int width_, height_;
  int fd_ = -1;
  int pid_ = -1;
};

}  // namespace tubule
