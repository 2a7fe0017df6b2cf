// Rendering the animation to a movie from the viewer, in the background: a thread with its own Model,
// library and Renderer (built from a snapshot of the scene, so editing goes on meanwhile), rendering
// every frame at the scene's [render] size and spp with the scene's camera, as `tubule render` does,
// into an H.264 MP4 through ffmpeg (a path ending in .mp4) or PNG frames in a directory. Progress and
// errors are read by the UI thread; cancelling stops after the frame in progress.
#pragma once

#include "scene/scene.h"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

namespace tubule::viewer {

struct MovieProgress {
  std::int64_t done = 0, total = 0;
  std::int64_t blank = 0;  // frames that show nothing but the background (as `tubule render` warns)
  bool running = false, finished = false, cancelled = false;
  std::string error;
  std::string output;
  double elapsed_s = 0.0;
};

class MovieJob {
 public:
  MovieJob() = default;
  ~MovieJob();  // cancels and waits
  MovieJob(const MovieJob&) = delete;
  MovieJob& operator=(const MovieJob&) = delete;

  // Starts (if none is running). Errors found before rendering are reported in progress().error.
  void start(const Scene& scene, const std::filesystem::path& output);
  void cancel();
  MovieProgress progress() const;

 private:
  void run(Scene scene, std::filesystem::path output);
  std::thread thread_;
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  MovieProgress progress_;
};

}  // namespace tubule::viewer
