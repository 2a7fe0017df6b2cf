// `tubule view [SCENE]`: the interactive sandbox (apps/viewer). Without SCENE it opens the built-in
// default scene. --screenshot writes the window after N UI frames and quits (tests, documentation).
#include "cli_values.h"
#include "commands.h"
#include "core/error.h"
#include "default_scene.h"
#include "viewer/viewer.h"

#include <fmt/format.h>

#include <memory>

namespace tubule::cli {

void add_view_command(CLI::App& app, GlobalOptions& global) {
  auto opts = std::make_shared<viewer::ViewerOptions>();
  auto size = std::make_shared<std::string>("1280x800");
  CLI::App* cmd = app.add_subcommand(
      "view", "Open the interactive viewer: the ray-traced animation with every parameter in panels.\n"
              "Reloads the scene when it changes on disk. Needs an X display (or: xvfb-run -a tubule view ...).\n"
              "Example: tubule view scenes/sphere-pillar.toml");
  cmd->add_option("scene", opts->scene_path, "scene file (TOML); omit for the built-in default scene");
  cmd->add_option("--size", *size, "window size WIDTHxHEIGHT in pixels (default 1280x800)");
  cmd->add_option("--render-scale", opts->render_scale, "rendered pixels per window pixel of the image (default 0.5)")
      ->check(finite_range(0.05, 2.0));
  cmd->add_option("--screenshot", opts->screenshot, "write the window to this PNG after --after-frames UI frames, then quit");
  cmd->add_option("--after-frames", opts->after_frames, "UI frames before the screenshot (default 30)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--time", opts->start_time_s, "scene time to open at, in seconds")->check(finite_range(0.0, 1e9));
  cmd->add_option("--tab", opts->open_tab, "panel to open: a scene table (e.g. render, microtubules), View or Files");
  cmd->add_flag("--settle", opts->settle, "the screenshot also waits until the image has all its samples");
  cmd->add_option("--status", opts->status_path, "keep a status file (frames, samples, errors, reloads) for scripts");
  cmd->add_option("--widget-map", opts->widget_map_path, "keep a file of where each widget is (for GUI tests)");
  cmd->add_option("--ini", opts->ini_path, "ImGui settings file (default: none)");
  cmd->add_option("--quit-after", opts->quit_after_s, "close after this many seconds")->check(finite_range(0.0, 1e6));
  cmd->add_option("--measure", opts->measure_s, "redraw continuously for this many seconds, print UI frame rates, quit")
      ->check(finite_range(0.0, 1e6));
  cmd->add_flag("--measure-orbit", opts->measure_orbit, "while measuring, turn the camera every frame");
  cmd->callback([opts, size, &global] {
    auto [w, h] = parse_size(*size, "--size", 320, 240, "1280x800");
    opts->width = w;
    opts->height = h;
    opts->builtin_scene_toml = kDefaultSceneToml;
    opts->quiet = global.quiet;
    int rc = viewer::run_viewer(*opts);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace tubule::cli
