#include "render/video.h"

#include "core/error.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace tubule {

std::string find_ffmpeg() {
  if (const char* e = std::getenv("TUBULE_FFMPEG"); e && *e) return access(e, X_OK) == 0 ? e : "";
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (dir.empty()) continue;
    std::string p = dir + "/ffmpeg";
    if (access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

void check_video_possible(int width, int height) {
  if (width % 2 || height % 2)
    throw InputError({}, fmt::format("video size {}x{} is odd: H.264 with yuv420p needs an even width and height "
                                     "(e.g. --size {}x{})",
                                     width, height, width + width % 2, height + height % 2));
  if (find_ffmpeg().empty())
    throw InputError({}, "ffmpeg was not found on PATH (install it: scripts/install-deps.sh, or set TUBULE_FFMPEG); "
                         "PNG frames can still be written without --video");
}

void check_video_path(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError({path.string()}, "--video: this is a directory; give the video's file name (e.g. out/movie.mp4)");
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError({path.string()}, fmt::format("--video: the directory '{}' does not exist", dir.string()));
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError({path.string()}, fmt::format("--video: the directory '{}' is not writable", dir.string()));
}

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  check_video_possible(width, height);
  check_video_path(path);
  ::signal(SIGPIPE, SIG_IGN);
  std::string ffmpeg = find_ffmpeg();
  temp_ = path_;
  temp_ += ".partial.mp4";
  log_ = path_;
  log_ += ".ffmpeg.log";
  temp_guard_.emplace(temp_);
  log_guard_.emplace(log_);
  {
    std::ofstream probe(temp_, std::ios::binary);
    if (!probe) throw InputError({path_.string()}, "cannot write the video here (does the directory exist, and is it writable?)");
  }
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  std::vector<std::string> args = {ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
                                   fmt::format("{}x{}", width, height), "-r", fmt::format("{}", fps), "-i", "-",
                                   "-c:v", "libx264", "-preset", "medium", "-crf", "18", "-pix_fmt", "yuv420p",
                                   "-movflags", "+faststart", "-f", "mp4", temp_.string()};
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    dup2(fds[0], 0);
    close(fds[0]);
    close(fds[1]);
    int log = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) dup2(log, 1), dup2(log, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(fds[0]);
  fd_ = fds[1];
  pid_ = pid;
}

VideoWriter::~VideoWriter() {
  if (fd_ >= 0) close(fd_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void VideoWriter::add(const RgbImage& frame) {
  TUBULE_CHECK_EQ(frame.width, width_);
  TUBULE_CHECK_EQ(frame.height, height_);
  const std::uint8_t* p = frame.rgb.data();
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    ssize_t n = write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      std::string msg = fmt::format("ffmpeg stopped while encoding {} ({})", path_.string(), std::strerror(errno));
      finish();  // reports ffmpeg's own message if it has one
      throw InputError({path_.string()}, msg);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void VideoWriter::finish() {
  if (pid_ <= 0) return;
  close(fd_);
  fd_ = -1;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log_);
    std::stringstream msg;
    msg << in.rdbuf();
    std::filesystem::remove(temp_, ec);
    throw InputError({path_.string()}, fmt::format("ffmpeg failed (exit status {}): {}",
                                                   WIFEXITED(status) ? WEXITSTATUS(status) : -1, msg.str()));
  }
  std::filesystem::remove(log_, ec);
  std::filesystem::rename(temp_, path_, ec);
  if (ec) throw InputError({path_.string()}, fmt::format("cannot move the finished video into place: {}", ec.message()));
}

}  // namespace tubule
