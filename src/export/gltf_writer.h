// glTF 2.0 binary (.glb) export of a scene's instances, for Blender, three.js, Unity and other DCC tools.
// Written here (JSON + one binary chunk; no TinyGLTF needed), atomically.
//
// Geometry: one mesh per molecule template, level of detail and colour in use: the template's spheres
// at the chosen level, each tessellated as an icosphere (subdivided twice for templates of up to 64
// spheres, once up to 4096, else a plain icosahedron: low-poly, and friendly to sphere impostors,
// whose centre and radius a shader can recover from any vertex and the normal). Materials: one per
// colour, metallic 0, in the scene's colours (linear RGB, as glTF's baseColorFactor is).
//
// Two forms:
//   Instanced  one frame; every mesh is one node with EXT_mesh_gpu_instancing (TRANSLATION, ROTATION
//              per instance): about 28 bytes per instance, for huge static scenes. The extension is
//              listed as used, not required: a viewer without it (Blender before 3.6) shows each
//              mesh once, at the origin.
//   Animated   frames A..B; every instance seen in any of them is a node sharing its mesh, with one
//              LINEAR keyframe of translation and rotation per frame (t = frame / fps). Instances are
//              followed by identity: (mt, pf, row, subunit) for microtubule dimers, which come and go as
//              a microtubule grows and shrinks, their order for the others. A node absent from a frame
//              has a STEP scale key of 0 there (and holds its nearest pose), 1 where present. Colour
//              and template are those of the frame where the instance first appears.
// Camera: with GltfOptions::camera, the scene's camera as a glTF perspective camera (its vertical field
// of view and the image's aspect ratio from the first frame; core glTF cannot animate them), on a node
// placed at the first frame or, animated, keyed per frame like the instances: Blender then renders the
// animation from tubule's camera path (a followed microtubule end included).
// Units and axes: 1 glTF unit = 1 nm (asset.extras.unit = "nm"; glTF's nominal unit is the metre, which
// would make a molecule 1e-9 units wide), and the scene's +z up becomes glTF's +y up:
// (x, y, z) -> (x, z, -y), so the scene stands upright in Blender and web viewers.
#pragma once

#include "anim/frame.h"
#include "molecule/template.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace tubule {

enum class GltfForm { Instanced, Animated };

// The scene's camera at a frame: position (nm), unit forward and up (scene axes), vertical field of view.
struct GltfCameraPose {
  Vec3 position{0.0f}, forward{0.0f, 1.0f, 0.0f}, up{0.0f, 0.0f, 1.0f};
  float yfov_rad = 0.7f;
};
using CameraSource = std::function<GltfCameraPose(std::int64_t frame)>;

struct GltfOptions {
  GltfForm form = GltfForm::Instanced;
  Lod lod = Lod::Residues;
  std::int64_t first_frame = 0, last_frame = 0;  // inclusive; Instanced needs first == last
  double fps = 30.0;
  // Limits, past which the other form (or a coarser choice) is suggested instead of writing a file
  // that viewers cannot open: Blender and browsers slow to a crawl beyond some 10^4 animated nodes,
  // and a GLB's length field is 32 bits.
  std::size_t max_animated_nodes = 50000;
  std::uint64_t max_bytes = 2000000000ull;
  CameraSource camera;               // empty: no camera in the file
  double aspect_ratio = 16.0 / 9.0;  // of the camera's image (the scene's render.width / height)
};

// Colour (linear RGB) of instance k of a frame.
using InstanceColour = std::function<Vec3(const Frame& frame, std::size_t k)>;
// Fills `out` with frame number `frame` of the scene.
using FrameSource = std::function<void(std::int64_t frame, Frame& out)>;

struct GltfEstimate {
  std::size_t meshes = 0;     // template x colour combinations in use
  std::size_t instances = 0;  // in the fullest frame
  std::size_t varying = 0;    // animated nodes absent from some frame (with a scale channel)
  std::size_t frames = 0;
  std::size_t nodes = 0;
  std::uint64_t bytes = 0;    // of the whole .glb, within a few per cent
  std::string summary() const;  // "1,234 instances of 6 meshes, 240 frames as 1,234 animated nodes: about 12.3 MB"
};

// Counts and size: from the first frame (Instanced), or every frame (Animated: the nodes are the union
// of the frames' instances), evaluated through `source`.
GltfEstimate estimate_glb(const MoleculeLibrary& library, const FrameSource& source, const GltfOptions& options,
                          const InstanceColour& colour);

// Throws InputError when the estimate exceeds the options' limits, saying which form or option fits.
void check_glb_fits(const GltfEstimate& estimate, const GltfOptions& options);

// Evaluates the frames, checks the limits and writes the file atomically.
void write_glb(const std::filesystem::path& path, const MoleculeLibrary& library, const FrameSource& source,
               const GltfOptions& options, const InstanceColour& colour);

}  // namespace tubule
