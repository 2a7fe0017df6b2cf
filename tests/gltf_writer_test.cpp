// The glTF binary export, read back with TinyGLTF (an independent reader): both forms, their counts,
// transforms, axes and units, materials, and the size limits that suggest the other form.
#include "export/gltf_writer.h"
#include "model/model.h"
#include "molecule/dna_template.h"
#include "molecule/tubulin.h"
#include "scene/scene_io.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <filesystem>
#include <memory>

namespace tubule {
namespace {

namespace fs = std::filesystem;

struct GlbCase {
  Scene scene;
  Model model;
  MoleculeLibrary library;
  FrameSource source;
  InstanceColour colour;
};

// On the heap: the frame source and colour refer to the case's own members.
std::unique_ptr<GlbCase> scene_case(const std::string& toml, const char* name) {
  auto c = std::make_unique<GlbCase>();
  GlbCase& s = *c;
  s.scene = read_scene_string(toml, name).scene;
  s.model = build_model(s.scene);
  s.source = [&m = s.model, &sc = s.scene](std::int64_t frame, Frame& out) { evaluate(m, sc.frame_time(frame), out); };
  return c;
}

std::unique_ptr<GlbCase> dna_case(int base_pairs) {
  auto c = scene_case("[scene]\nfps = 4\nduration_s = 2.0\n[dna]\nbase_pairs = " + std::to_string(base_pairs) +
                          "\nsequence = \"AAGC\"\n[dna.unwind]\nstart_s = 0.25\nend_s = 1.75\ntravel_s = 0.5\n",
                      "glb.toml");
  for (auto& t : dna_templates()) c->library.templates.push_back(std::move(t));
  c->colour = [&lib = c->library](const Frame& f, std::size_t k) { return *lib.templates[f.template_id[k]].colour; };
  return c;
}

GltfOptions animated_blobs(std::int64_t first, std::int64_t last, double fps) {
  GltfOptions o;
  o.form = GltfForm::Animated;
  o.lod = Lod::Blob;
  o.first_frame = first;
  o.last_frame = last;
  o.fps = fps;
  return o;
}

tinygltf::Model load(const fs::path& p) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  bool ok = loader.LoadBinaryFromFile(&m, &err, &warn, p.string());
  EXPECT_TRUE(ok) << err << warn;
  return m;
}

const float* floats(const tinygltf::Model& m, int accessor) {
  const auto& a = m.accessors[accessor];
  const auto& v = m.bufferViews[a.bufferView];
  return reinterpret_cast<const float*>(m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset);
}

TEST(Gltf, InstancedFormHasOneNodePerMeshWithEveryInstance) {
  auto owner = dna_case(8);
  GlbCase& s = *owner;
  fs::path p = fs::temp_directory_path() / "tubule_gltf_instanced.glb";
  GltfOptions o;
  o.form = GltfForm::Instanced;
  o.lod = Lod::Atoms;
  write_glb(p, s.library, s.source, o, s.colour);
  tinygltf::Model m = load(p);
  // Templates in use: phosphate, sugar, and the four bases (AAGC on strand I, TTCG on strand II).
  EXPECT_EQ(m.meshes.size(), 6u);
  EXPECT_EQ(m.nodes.size(), 6u);
  EXPECT_EQ(m.materials.size(), 6u);
  ASSERT_EQ(m.extensionsUsed.size(), 1u);
  EXPECT_EQ(m.extensionsUsed[0], "EXT_mesh_gpu_instancing");
  EXPECT_TRUE(m.extensionsRequired.empty()) << "viewers without the extension must still open the file";
  std::size_t total = 0;
  Frame f;
  s.source(0, f);
  for (const auto& node : m.nodes) {
    ASSERT_TRUE(node.extensions.count("EXT_mesh_gpu_instancing")) << node.name;
    const auto& attr = node.extensions.at("EXT_mesh_gpu_instancing").Get("attributes");
    int ta = attr.Get("TRANSLATION").GetNumberAsInt(), ra = attr.Get("ROTATION").GetNumberAsInt();
    std::size_t count = m.accessors[ta].count;
    EXPECT_EQ(m.accessors[ra].count, count);
    total += count;
    // Rotations are unit quaternions.
    const float* q = floats(m, ra);
    for (std::size_t i = 0; i < count; ++i)
      EXPECT_NEAR(std::hypot(std::hypot(q[4 * i], q[4 * i + 1]), std::hypot(q[4 * i + 2], q[4 * i + 3])), 1.0, 1e-5);
  }
  EXPECT_EQ(total, f.size());
  // Phosphates are 16 instances (8 base pairs, 2 strands); the first is instance 0, y-up in nm.
  bool found = false;
  for (const auto& node : m.nodes) {
    if (node.name.rfind("phosphate", 0) != 0) continue;
    found = true;
    int ta = node.extensions.at("EXT_mesh_gpu_instancing").Get("attributes").Get("TRANSLATION").GetNumberAsInt();
    EXPECT_EQ(m.accessors[ta].count, 16u);
    const float* t = floats(m, ta);
    EXPECT_FLOAT_EQ(t[0], f.px[0]);
    EXPECT_FLOAT_EQ(t[1], f.pz[0]);   // scene +z is glTF +y
    EXPECT_FLOAT_EQ(t[2], -f.py[0]);
  }
  EXPECT_TRUE(found);
  // Materials in the scene's colours.
  bool red = false;
  for (const auto& mat : m.materials) {
    const auto& c = mat.pbrMetallicRoughness.baseColorFactor;
    if (std::abs(c[0] - 0.85) < 1e-6 && std::abs(c[1] - 0.22) < 1e-6) red = true;
  }
  EXPECT_TRUE(red) << "adenine red";
  fs::remove(p);
}

TEST(Gltf, AnimatedFormHasOneNodePerInstanceAndOneKeyPerFrame) {
  auto owner = dna_case(4);
  GlbCase& s = *owner;
  fs::path p = fs::temp_directory_path() / "tubule_gltf_animated.glb";
  GltfOptions o = animated_blobs(2, 8, s.scene.scene.fps);
  write_glb(p, s.library, s.source, o, s.colour);
  tinygltf::Model m = load(p);
  ASSERT_EQ(m.nodes.size(), 24u);  // 4 base pairs x 6 groups
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].channels.size(), 48u);
  const auto& sampler = m.animations[0].samplers[0];
  EXPECT_EQ(m.accessors[sampler.input].count, 7u);
  const float* times = floats(m, sampler.input);
  EXPECT_FLOAT_EQ(times[0], 0.5f);  // frame 2 at 4 fps
  EXPECT_FLOAT_EQ(times[6], 2.0f);
  // Node 6 (base pair 1, phosphate of strand I) at frame 5 matches the model.
  Frame f;
  s.source(5, f);
  const auto& ch = m.animations[0].channels;
  for (const auto& c : ch) {
    if (c.target_node != 6 || c.target_path != "translation") continue;
    const float* t = floats(m, m.animations[0].samplers[c.sampler].output);
    EXPECT_FLOAT_EQ(t[3 * 3 + 0], f.px[6]);
    EXPECT_FLOAT_EQ(t[3 * 3 + 1], f.pz[6]);
    EXPECT_FLOAT_EQ(t[3 * 3 + 2], -f.py[6]);
  }
  // Nodes share meshes: 6 meshes for 24 nodes.
  EXPECT_EQ(m.meshes.size(), 6u);
  fs::remove(p);
}

TEST(Gltf, TheCameraIsAPerspectiveCameraKeyedWithTheInstances) {
  // A camera that slides along +x while looking along the scene's +x (up +z): in glTF (+y up) its node
  // moves along +x, and its rotation turns the camera's own -z (where a glTF camera looks) to +x and its
  // +y to +y.
  auto owner = dna_case(4);
  GlbCase& s = *owner;
  fs::path p = fs::temp_directory_path() / "tubule_gltf_camera.glb";
  GltfOptions o = animated_blobs(2, 8, s.scene.scene.fps);
  o.camera = [](std::int64_t frame) {
    return GltfCameraPose{Vec3(10.0f * static_cast<float>(frame), -3.0f, 7.0f), Vec3(1, 0, 0), Vec3(0, 0, 1), 0.5f};
  };
  o.aspect_ratio = 2.0;
  write_glb(p, s.library, s.source, o, s.colour);
  tinygltf::Model m = load(p);
  ASSERT_EQ(m.cameras.size(), 1u);
  EXPECT_EQ(m.cameras[0].type, "perspective");
  EXPECT_NEAR(m.cameras[0].perspective.yfov, 0.5, 1e-6);
  EXPECT_NEAR(m.cameras[0].perspective.aspectRatio, 2.0, 1e-6);
  ASSERT_EQ(m.nodes.size(), 25u);  // 24 instances and the camera
  int node = -1;
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.nodes[i].camera == 0) node = static_cast<int>(i);
  ASSERT_GE(node, 0);
  EXPECT_EQ(m.animations[0].channels.size(), 48u + 2u);
  int keyed = 0;
  for (const auto& c : m.animations[0].channels) {
    if (c.target_node != node) continue;
    ++keyed;
    const auto& sampler = m.animations[0].samplers[c.sampler];
    ASSERT_EQ(m.accessors[sampler.output].count, 7u);  // frames 2..8
    const float* v = floats(m, sampler.output);
    if (c.target_path == "translation") {
      EXPECT_FLOAT_EQ(v[0], 20.0f);  // frame 2: (20, -3, 7) -> (20, 7, 3)
      EXPECT_FLOAT_EQ(v[1], 7.0f);
      EXPECT_FLOAT_EQ(v[2], 3.0f);
      EXPECT_FLOAT_EQ(v[6 * 3], 80.0f);  // frame 8
    } else {
      ASSERT_EQ(c.target_path, "rotation");
      Quat q(v[3], v[0], v[1], v[2]);  // glTF: x, y, z, w
      Vec3 looks = q * Vec3(0, 0, -1), up = q * Vec3(0, 1, 0);
      EXPECT_NEAR(looks.x, 1.0f, 1e-5f);
      EXPECT_NEAR(up.y, 1.0f, 1e-5f);
    }
  }
  EXPECT_EQ(keyed, 2);
  // The instanced form places the camera once; no camera source, no camera.
  GltfOptions still;
  still.lod = Lod::Blob;
  still.first_frame = still.last_frame = 4;
  still.camera = o.camera;
  write_glb(p, s.library, s.source, still, s.colour);
  tinygltf::Model one = load(p);
  ASSERT_EQ(one.cameras.size(), 1u);
  EXPECT_TRUE(one.animations.empty());
  still.camera = nullptr;
  write_glb(p, s.library, s.source, still, s.colour);
  EXPECT_TRUE(load(p).cameras.empty());
  fs::remove(p);
}

TEST(Gltf, AnimatedFormFollowsInstancesThatComeAndGo) {
  // A microtubule grows for 3 frames, then shrinks: dimers appear, then go.
  auto c = scene_case("[scene]\nfps = 4\nduration_s = 2.0\n[microtubules]\ncount = 1\nlayout = \"line\"\n"
                      "fiber_length_um = 0.2\n[microtubules.dynamics]\nsource = \"keyframes\"\n"
                      "length_um = { keys = [[0.0, 0.03], [0.75, 0.1], [1.5, 0.04]], interp = \"linear\" }\n",
                      "grow.toml");
  GlbCase& s = *c;
  for (auto& t : builtin_tubulin()) s.library.templates.push_back(std::move(t));
  s.colour = [](const Frame& f, std::size_t k) { return f.subunit[k] == Subunit::Alpha ? Vec3(1, 0, 0) : Vec3(0, 0, 1); };
  GltfOptions o = animated_blobs(0, 6, s.scene.scene.fps);
  std::vector<Frame> frames(7);
  for (int k = 0; k < 7; ++k) s.source(k, frames[static_cast<std::size_t>(k)]);
  ASSERT_LT(frames[0].size(), frames[3].size());
  ASSERT_GT(frames[3].size(), frames[6].size());
  GltfEstimate e = estimate_glb(s.library, s.source, o, s.colour);
  EXPECT_EQ(e.instances, frames[3].size());
  EXPECT_GT(e.varying, 0u);
  fs::path p = fs::temp_directory_path() / "tubule_gltf_changing.glb";
  write_glb(p, s.library, s.source, o, s.colour);
  tinygltf::Model m = load(p);
  EXPECT_EQ(m.nodes.size(), e.nodes);
  // Per frame: the nodes at scale != 0 are the frame's instances, each at its pose.
  std::vector<std::size_t> shown(7, 0);
  std::vector<const float*> scale(m.nodes.size(), nullptr), translation(m.nodes.size(), nullptr);
  for (const auto& ch : m.animations[0].channels) {
    const auto& sampler = m.animations[0].samplers[static_cast<std::size_t>(ch.sampler)];
    if (ch.target_path == "scale") {
      EXPECT_EQ(sampler.interpolation, "STEP");
      scale[static_cast<std::size_t>(ch.target_node)] = floats(m, sampler.output);
    }
    if (ch.target_path == "translation") translation[static_cast<std::size_t>(ch.target_node)] = floats(m, sampler.output);
  }
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    for (std::size_t fi = 0; fi < 7; ++fi) shown[fi] += !scale[n] || scale[n][3 * fi] > 0.0f ? 1 : 0;
  for (std::size_t fi = 0; fi < 7; ++fi) EXPECT_EQ(shown[fi], frames[fi].size()) << "frame " << fi;
  // The last instance of frame 3 (the tip) is a node that is absent in frame 0, and at frame 3 sits where the model puts it.
  const Frame& f3 = frames[3];
  std::size_t k = f3.size() - 1;
  bool found = false;
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    if (!scale[n] || scale[n][9] == 0.0f) continue;
    const float* t = translation[n] + 9;
    if (std::abs(t[0] - f3.px[k]) < 1e-4f && std::abs(t[1] - f3.pz[k]) < 1e-4f && std::abs(t[2] + f3.py[k]) < 1e-4f) {
      found = true;
      EXPECT_EQ(scale[n][0], 0.0f);
      EXPECT_EQ(m.nodes[n].scale, (std::vector<double>{0, 0, 0}));
    }
  }
  EXPECT_TRUE(found);
  fs::remove(p);
}

TEST(Gltf, TooLargeForAFormSaysWhichFits) {
  auto owner = dna_case(40);
  GlbCase& s = *owner;
  GltfOptions o;
  o.form = GltfForm::Animated;
  o.first_frame = 0;
  o.last_frame = 8;
  o.max_animated_nodes = 100;
  GltfEstimate e = estimate_glb(s.library, s.source, o, s.colour);
  EXPECT_EQ(e.nodes, 240u);
  EXPECT_EQ(e.frames, 9u);
  EXPECT_NE(e.summary().find("240 instances of 6 meshes"), std::string::npos) << e.summary();
  try {
    check_glb_fits(e, o);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("drop --animated"), std::string::npos) << err.what();
  }
  GltfOptions inst;
  inst.form = GltfForm::Instanced;
  inst.first_frame = 0;
  inst.last_frame = 3;
  try {
    check_glb_fits(estimate_glb(s.library, s.source, inst, s.colour), inst);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("--animated"), std::string::npos) << err.what();
  }
  inst.last_frame = 0;
  inst.max_bytes = 1000;
  try {
    check_glb_fits(estimate_glb(s.library, s.source, inst, s.colour), inst);
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("--lod"), std::string::npos) << err.what();
  }
  // The estimate is close to the real size.
  fs::path p = fs::temp_directory_path() / "tubule_gltf_size.glb";
  o.max_animated_nodes = 1000;
  write_glb(p, s.library, s.source, o, s.colour);
  double real = static_cast<double>(fs::file_size(p));
  EXPECT_NEAR(static_cast<double>(estimate_glb(s.library, s.source, o, s.colour).bytes) / real, 1.0, 0.25);
  fs::remove(p);
}

}  // namespace
}  // namespace tubule
