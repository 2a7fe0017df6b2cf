// `tubule view`: the interactive sandbox (GLFW window, Dear ImGui 1.86 panels, OpenGL through epoxy
// only to show the ray-traced image and the UI). The Scene value is the state (STYLE.md principle 8):
// the panels edit it, each edit is validated by a round trip through the scene reader, and the last
// valid scene is what the background RenderWorker shows. Only this layer includes GLFW, GL or ImGui.
//
// Test and documentation hooks, all headless-friendly: --screenshot FILE after N UI frames, a status
// file (frames, samples, errors, reloads), a widget map (where every parameter widget is, so a test
// can drag it with real X input), and a measuring mode for the UI frame rate.
#pragma once

#include <string>

namespace tubule::viewer {

struct ViewerOptions {
  std::string scene_path;          // "" = the built-in scene below
  std::string builtin_scene_toml;  // used when scene_path is empty
  int width = 1280, height = 800;  // window, px
  float render_scale = 0.5f;       // rendered pixels per image-area pixel (the GPU enlarges)
  std::string screenshot;          // write the window to this PNG after `after_frames` UI frames, then quit
  int after_frames = 30;
  bool settle = false;             // the screenshot also waits for the image to converge (bounded)
  std::string status_path;         // key = value lines, rewritten a few times per second
  std::string widget_map_path;     // "key x0 y0 x1 y1" lines, rewritten when the layout changes
  std::string ini_path;            // ImGui's .ini ("" = none: the layout is fixed anyway)
  double quit_after_s = 0.0;       // > 0: close after this long (a bound for tests)
  double measure_s = 0.0;          // > 0: redraw continuously, print UI frame statistics, quit
  bool measure_orbit = false;      // while measuring, turn the camera every frame
  double start_time_s = 0.0;        // scene time to open at
  std::string open_tab;             // panel tab to open: a scene table ("render", "microtubules"), "View", "Files"
  bool quiet = false;
};

// Runs until the window is closed. Throws InputError when the scene cannot be read or no window can
// be opened (no X display); returns the process exit code otherwise.
int run_viewer(const ViewerOptions& options);

}  // namespace tubule::viewer
