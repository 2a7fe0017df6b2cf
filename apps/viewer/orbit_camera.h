// The viewer's interactive camera: orbit about a target, pan, zoom (dolly) and fly, as plain math on
// values (no window, no GL), so it is unit-tested headless. Up is the scene's +z, as in the framing
// camera of render/camera.h; angles in radians, distances in nm. `bookmark_of` turns the current view
// into a [[camera.bookmark]] of the scene, `camera_key_of` into a [[camera.key]] of its camera path.
#pragma once

#include "render/camera.h"
#include "scene/render_params.h"

#include <string>

namespace tubule::viewer {

struct OrbitCamera {
  Vec3 target{0.0f};
  float distance_nm = 100.0f;
  float azimuth_rad = 0.0f;    // about +z; 0 = looking from +x towards the target
  float elevation_rad = 0.0f;  // above the horizon, within +-89 degrees
  float fov_y_rad = 0.7f;
  float aperture_nm = 0.0f;

  Vec3 position() const;
  // A pinhole (or thin lens when aperture_nm > 0) camera focused on the target.
  Camera camera() const;

  // Mouse motion in pixels of a viewport `viewport_h` pixels high.
  void orbit(float dx_px, float dy_px);
  void pan(float dx_px, float dy_px, float viewport_h);
  void zoom(float wheel_steps);  // > 0 moves closer
  // Moves target and eye together along the view axes (forward, right, up), in units of
  // `distance_nm` per second, for `dt_s` seconds.
  void fly(float forward, float right, float up, float dt_s);
  // Keeps the direction, looks at `point` from `distance` (0 = keep the distance).
  void focus(Vec3 point, float distance = 0.0f);
};

// The orbit camera that sees what `c` sees (target at its focus distance; roll is dropped).
OrbitCamera orbit_from(const Camera& c);

// A named bookmark of the orbit camera's view (up is +z, the orbit camera has no roll).
CameraBookmark bookmark_of(const OrbitCamera& c, std::string name);
// The orbit camera seeing a bookmark's view, with the scene's lens at t.
OrbitCamera orbit_from(const CameraParams& p, const CameraBookmark& b, double t, bool depth_of_field);

// A camera-path key at time t_s reproducing the orbit camera's view.
// follow_offset: how far camera.follow_microtubule moves the path at t_s (the key is the view less it).
CameraKey camera_key_of(const OrbitCamera& c, double t_s, Vec3 follow_offset = Vec3(0.0f));
// Inserts `key` into `keys` in time order, replacing a key at the same time (within 1e-6 s).
void insert_camera_key(std::vector<CameraKey>& keys, const CameraKey& key);

}  // namespace tubule::viewer
