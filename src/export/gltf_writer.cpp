#include "export/gltf_writer.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "export/json_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

namespace tubule {
namespace {

// ---- geometry --------------------------------------------------------------------------------

struct UnitSphere {
  std::vector<Vec3> v;
  std::vector<std::uint32_t> tri;
};

UnitSphere icosphere(int subdivisions) {
  const float a = 0.525731112119133606f, b = 0.850650808352039932f;  // unit icosahedron (1, phi) / |.|
  UnitSphere s;
  s.v = {{-a, b, 0}, {a, b, 0}, {-a, -b, 0}, {a, -b, 0}, {0, -a, b}, {0, a, b},
         {0, -a, -b}, {0, a, -b}, {b, 0, -a}, {b, 0, a}, {-b, 0, -a}, {-b, 0, a}};
  s.tri = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
           3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t i, std::uint32_t j) {
      auto key = std::minmax(i, j);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.v.push_back(glm::normalize(s.v[i] + s.v[j]));
      auto k = static_cast<std::uint32_t>(s.v.size() - 1);
      mid.emplace(key, k);
      return k;
    };
    std::vector<std::uint32_t> next;
    for (std::size_t t = 0; t < s.tri.size(); t += 3) {
      std::uint32_t i = s.tri[t], j = s.tri[t + 1], k = s.tri[t + 2];
      std::uint32_t ij = midpoint(i, j), jk = midpoint(j, k), ki = midpoint(k, i);
      next.insert(next.end(), {i, ij, ki, j, jk, ij, k, ki, jk, ij, jk, ki});
    }
    s.tri = std::move(next);
  }
  return s;
}

const UnitSphere& unit_sphere_for(std::size_t spheres) {
  static const std::array<UnitSphere, 3> kLevels = {icosphere(0), icosphere(1), icosphere(2)};
  return spheres <= 64 ? kLevels[2] : (spheres <= 4096 ? kLevels[1] : kLevels[0]);
}

// The scene's z-up to glTF's y-up.
Vec3 to_gltf(const Vec3& p) { return {p.x, p.z, -p.y}; }
std::array<float, 4> to_gltf_xyzw(Quat q) {
  q = glm::normalize(q);
  return {q.x, q.z, -q.y, q.w};
}

std::uint64_t mesh_bytes(std::size_t spheres) {
  const UnitSphere& u = unit_sphere_for(spheres);
  return spheres * (u.v.size() * 24 + u.tri.size() * 4);
}

// ---- planning: meshes (template x colour) and the instances of each ----------------------------

struct Plan {
  std::vector<Vec3> colours;
  struct Mesh {
    std::uint16_t template_id;
    std::size_t colour;
    std::vector<std::uint32_t> members;  // instance indices
  };
  std::vector<Mesh> meshes;
  std::vector<std::uint32_t> mesh_of;  // per instance
};

Plan plan(const MoleculeLibrary& lib, const Frame& f, const InstanceColour& colour) {
  Plan p;
  std::map<std::pair<std::uint16_t, std::size_t>, std::size_t> index;
  p.mesh_of.resize(f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    TUBULE_CHECK_LT(static_cast<std::size_t>(f.template_id[k]), lib.templates.size());
    Vec3 c = colour(f, k);
    std::size_t ci = 0;
    while (ci < p.colours.size() && p.colours[ci] != c) ++ci;
    if (ci == p.colours.size()) p.colours.push_back(c);
    auto [it, inserted] = index.try_emplace({f.template_id[k], ci}, p.meshes.size());
    if (inserted) p.meshes.push_back({f.template_id[k], ci, {}});
    p.meshes[it->second].members.push_back(static_cast<std::uint32_t>(k));
    p.mesh_of[k] = static_cast<std::uint32_t>(it->second);
  }
  return p;
}

// ---- the animated form's nodes: every instance that appears in any frame --------------------------

// An instance's identity across frames: (mt, pf, row, subunit) for microtubule instances, which come and
// go as the microtubule grows and shrinks; for the others (mt = -1: assemblies, DNA), whose number does
// not change, their place among them.
std::uint64_t identity(const Frame& f, std::size_t k, std::uint64_t ordinal) {
  if (f.mt[k] < 0) return (1ull << 63) | ordinal;
  TUBULE_CHECK(f.mt[k] < (1 << 20) && f.pf[k] >= -1 && f.pf[k] < (1 << 10) - 1 && f.row[k] >= -1);
  return (static_cast<std::uint64_t>(f.mt[k]) << 43) | (static_cast<std::uint64_t>(f.pf[k] + 1) << 33) |
         (static_cast<std::uint64_t>(f.row[k] + 1) << 2) | static_cast<std::uint64_t>(f.subunit[k]);
}

// Node per instance of frame f (its index in the union), adding instances seen for the first time to
// `nodes` (the union, holding each instance as it first appeared).
std::vector<std::uint32_t> match_nodes(const Frame& f, std::unordered_map<std::uint64_t, std::uint32_t>& node_of,
                                       Frame* nodes, std::int64_t frame) {
  std::vector<std::uint32_t> out(f.size());
  std::uint64_t ordinal = 0;
  std::vector<std::size_t> fresh;
  for (std::size_t k = 0; k < f.size(); ++k) {
    std::uint64_t key = identity(f, k, f.mt[k] < 0 ? ordinal++ : 0);
    auto [it, inserted] = node_of.try_emplace(key, static_cast<std::uint32_t>(node_of.size()));
    if (inserted) {
      TUBULE_CHECK(nodes);
      fresh.push_back(k);
    }
    out[k] = it->second;
  }
  if (!fresh.empty()) append(*nodes, subset(f, fresh));
  std::vector<bool> seen(node_of.size(), false);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (seen[out[k]])
      throw InputError({}, fmt::format("frame {}: two instances share the identity mt {} pf {} row {} {}, so the animated "
                                       "glTF form cannot follow them from frame to frame",
                                       frame, f.mt[k], f.pf[k], f.row[k], subunit_name(f.subunit[k])));
    seen[out[k]] = true;
  }
  return out;
}

struct NodeUnion {
  Frame nodes;                                // each instance as it first appeared: template, colour, identity
  std::unordered_map<std::uint64_t, std::uint32_t> node_of;  // identity -> node
  std::vector<std::uint32_t> frames_present;  // per node
  std::size_t most = 0;                       // instances in the fullest frame
};

NodeUnion collect_nodes(const FrameSource& source, std::int64_t first, std::int64_t last) {
  NodeUnion u;
  Frame f;
  for (std::int64_t frame = first; frame <= last; ++frame) {
    source(frame, f);
    std::vector<std::uint32_t> nodes = match_nodes(f, u.node_of, &u.nodes, frame);
    u.frames_present.resize(u.nodes.size(), 0);
    for (std::uint32_t n : nodes) ++u.frames_present[n];
    u.most = std::max(u.most, f.size());
  }
  return u;
}

std::string with_commas(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string megabytes(std::uint64_t bytes) {
  if (bytes < 10000) return fmt::format("{} bytes", bytes);
  if (bytes < 10000000) return fmt::format("{:.1f} kB", bytes / 1e3);
  if (bytes < 10000000000ull) return fmt::format("{:.1f} MB", bytes / 1e6);
  return fmt::format("{:.1f} GB", bytes / 1e9);
}

// ---- the GLB writer ------------------------------------------------------------------------------

class GlbBuilder {
 public:
  // Appends raw bytes as a bufferView; returns its index.
  std::size_t view(const void* data, std::size_t bytes, int target = 0) {
    while (bin_.size() % 4) bin_.push_back('\0');
    std::size_t offset = bin_.size();
    bin_.append(static_cast<const char*>(data), bytes);
    views_.push_back(target ? fmt::format(R"({{"buffer":0,"byteOffset":{},"byteLength":{},"target":{}}})", offset, bytes, target)
                            : fmt::format(R"({{"buffer":0,"byteOffset":{},"byteLength":{}}})", offset, bytes));
    return views_.size() - 1;
  }
  std::size_t accessor(std::size_t view, int component, std::size_t count, const char* type, const std::string& extra = "") {
    accessors_.push_back(fmt::format(R"({{"bufferView":{},"componentType":{},"count":{},"type":"{}"{}}})", view,
                                     component, count, type, extra));
    return accessors_.size() - 1;
  }
  std::vector<std::string> meshes, materials, nodes, scene_nodes, samplers, channels, cameras;
  std::vector<std::string> extensions_used;

  std::string json(const std::string& extras) const {
    fmt::memory_buffer j;
    auto out = std::back_inserter(j);
    fmt::format_to(out, R"({{"asset":{{"version":"2.0","generator":"tubule","extras":{}}})", extras);
    if (!extensions_used.empty()) fmt::format_to(out, R"(,"extensionsUsed":["{}"])", fmt::join(extensions_used, "\",\""));
    fmt::format_to(out, R"(,"scene":0,"scenes":[{{"name":"tubule","nodes":[{}]}}])", fmt::join(scene_nodes, ","));
    fmt::format_to(out, R"(,"nodes":[{}],"meshes":[{}],"materials":[{}])", fmt::join(nodes, ","), fmt::join(meshes, ","),
                   fmt::join(materials, ","));
    if (!cameras.empty()) fmt::format_to(out, R"(,"cameras":[{}])", fmt::join(cameras, ","));
    if (!channels.empty())
      fmt::format_to(out, R"(,"animations":[{{"name":"tubule","samplers":[{}],"channels":[{}]}}])", fmt::join(samplers, ","),
                     fmt::join(channels, ","));
    fmt::format_to(out, R"(,"accessors":[{}],"bufferViews":[{}],"buffers":[{{"byteLength":{}}}]}})", fmt::join(accessors_, ","),
                   fmt::join(views_, ","), padded(bin_.size()));
    return std::string(j.data(), j.size());
  }

  void write(std::ostream& out, const std::string& extras) {
    std::string j = json(extras);
    while (j.size() % 4) j.push_back(' ');
    while (bin_.size() % 4) bin_.push_back('\0');
    std::uint64_t total = 12 + 8 + j.size() + 8 + bin_.size();
    if (total > 0xFFFFFFFFull)
      throw InputError({}, fmt::format("the glTF binary would be {}: more than a GLB file can hold (4 GB)", megabytes(total)));
    auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67u);  // "glTF"
    u32(2);
    u32(static_cast<std::uint32_t>(total));
    u32(static_cast<std::uint32_t>(j.size()));
    u32(0x4E4F534Au);  // JSON
    out.write(j.data(), static_cast<std::streamsize>(j.size()));
    u32(static_cast<std::uint32_t>(bin_.size()));
    u32(0x004E4942u);  // BIN
    out.write(bin_.data(), static_cast<std::streamsize>(bin_.size()));
  }

 private:
  static std::size_t padded(std::size_t n) { return (n + 3) / 4 * 4; }
  std::string bin_;
  std::vector<std::string> views_, accessors_;
};

constexpr int kFloat = 5126, kUint32 = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Keeps consecutive rotation keys (x, y, z, w) in the same hemisphere, so LINEAR interpolation takes the
// short way between them.
void same_hemisphere(const float* previous, float* r) {
  if (previous[0] * r[0] + previous[1] * r[1] + previous[2] * r[2] + previous[3] * r[3] < 0.0f)
    for (int c = 0; c < 4; ++c) r[c] = -r[c];
}

// A glTF camera looks down its local -z with +y up: its node's rotation takes local x, y, z to the
// camera's right, up and backward, in glTF's axes. x, y, z, w.
std::array<float, 4> camera_rotation(const GltfCameraPose& c) {
  const Vec3 back = -to_gltf(glm::normalize(c.forward));
  const Vec3 right = glm::normalize(glm::cross(to_gltf(c.up), back));
  const Vec3 up = glm::cross(back, right);
  const Quat q = glm::normalize(glm::quat_cast(glm::mat3(right, up, back)));
  return {q.x, q.y, q.z, q.w};
}

// The scene's camera (GltfOptions::camera): a perspective camera on a node placed at the first frame,
// and, given the animation's key times (`time_acc`, an accessor of `frames` times), keyed at each.
void add_camera(GlbBuilder& g, const GltfOptions& o, std::size_t frames, std::size_t time_acc, bool animated) {
  const GltfCameraPose first = o.camera(o.first_frame);
  // znear 0.1 nm: rays start at the camera in tubule; glTF needs a positive near plane. No zfar: infinite.
  g.cameras.push_back(fmt::format(
      R"({{"name":"tubule camera","type":"perspective","perspective":{{"yfov":{},"aspectRatio":{},"znear":0.1}}}})",
      first.yfov_rad, o.aspect_ratio));
  const Vec3 p0 = to_gltf(first.position);
  const auto r0 = camera_rotation(first);
  const std::size_t node = g.nodes.size();
  g.scene_nodes.push_back(std::to_string(node));
  g.nodes.push_back(
      fmt::format(R"({{"name":"tubule camera","camera":{},"translation":[{},{},{}],"rotation":[{},{},{},{}]}})",
                  g.cameras.size() - 1, p0.x, p0.y, p0.z, r0[0], r0[1], r0[2], r0[3]));
  if (!animated) return;
  std::vector<float> tr, rot;
  tr.reserve(frames * 3);
  rot.reserve(frames * 4);
  for (std::size_t fi = 0; fi < frames; ++fi) {
    const GltfCameraPose c = o.camera(o.first_frame + static_cast<std::int64_t>(fi));
    const Vec3 p = to_gltf(c.position);
    auto r = camera_rotation(c);
    if (fi > 0) same_hemisphere(&rot[rot.size() - 4], r.data());
    tr.insert(tr.end(), {p.x, p.y, p.z});
    rot.insert(rot.end(), r.begin(), r.end());
  }
  const std::size_t ta = g.accessor(g.view(tr.data(), tr.size() * 4), kFloat, frames, "VEC3");
  const std::size_t ra = g.accessor(g.view(rot.data(), rot.size() * 4), kFloat, frames, "VEC4");
  const std::size_t s = g.samplers.size();
  g.samplers.push_back(fmt::format(R"({{"input":{},"output":{},"interpolation":"LINEAR"}})", time_acc, ta));
  g.samplers.push_back(fmt::format(R"({{"input":{},"output":{},"interpolation":"LINEAR"}})", time_acc, ra));
  g.channels.push_back(fmt::format(R"({{"sampler":{},"target":{{"node":{},"path":"translation"}}}})", s, node));
  g.channels.push_back(fmt::format(R"({{"sampler":{},"target":{{"node":{},"path":"rotation"}}}})", s + 1, node));
}

void add_mesh(GlbBuilder& g, const MoleculeTemplate& t, Lod lod, std::size_t material, const std::string& name) {
  const auto& spheres = t.at(lod);
  const UnitSphere& u = unit_sphere_for(spheres.size());
  std::vector<float> pos, nor;
  std::vector<std::uint32_t> idx;
  pos.reserve(spheres.size() * u.v.size() * 3);
  nor.reserve(pos.capacity());
  Vec3 lo(1e30f), hi(-1e30f);
  for (const Sphere& s : spheres) {
    auto base = static_cast<std::uint32_t>(pos.size() / 3);
    for (const Vec3& v : u.v) {
      Vec3 p = to_gltf(s.center_nm + s.radius_nm * v), n = to_gltf(v);
      pos.insert(pos.end(), {p.x, p.y, p.z});
      nor.insert(nor.end(), {n.x, n.y, n.z});
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    for (std::uint32_t i : u.tri) idx.push_back(base + i);
  }
  std::size_t count = pos.size() / 3;
  std::size_t pa = g.accessor(g.view(pos.data(), pos.size() * 4, kArrayBuffer), kFloat, count, "VEC3",
                              fmt::format(R"(,"min":[{},{},{}],"max":[{},{},{}])", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z));
  std::size_t na = g.accessor(g.view(nor.data(), nor.size() * 4, kArrayBuffer), kFloat, count, "VEC3");
  std::size_t ia = g.accessor(g.view(idx.data(), idx.size() * 4, kElementArrayBuffer), kUint32, idx.size(), "SCALAR");
  g.meshes.push_back(fmt::format(R"({{"name":"{}","primitives":[{{"attributes":{{"POSITION":{},"NORMAL":{}}},"indices":{},"material":{}}}]}})",
                                 name, pa, na, ia, material));
}

}  // namespace

std::string GltfEstimate::summary() const {
  std::string form = nodes == meshes ? fmt::format("{} instanced node{}", nodes, nodes == 1 ? "" : "s")
                                     : fmt::format("{} animated nodes", with_commas(nodes));
  std::string coming = varying ? fmt::format(" ({} of them coming and going, scale 0 while absent)", with_commas(varying)) : "";
  return fmt::format("{} instance{} of {} mesh{}, {} frame{} as {}{}: about {}", with_commas(instances),
                     instances == 1 ? "" : "s", meshes, meshes == 1 ? "" : "es", frames, frames == 1 ? "" : "s", form,
                     coming, megabytes(bytes));
}

namespace {

// The estimate of a file whose nodes (Animated) or instances (Instanced) are those of `nodes`.
GltfEstimate estimate_for(const MoleculeLibrary& library, const Frame& nodes, std::size_t most, std::size_t varying,
                          const GltfOptions& o, const InstanceColour& colour) {
  Plan p = plan(library, nodes, colour);
  GltfEstimate e;
  e.meshes = p.meshes.size();
  e.instances = most;
  e.frames = static_cast<std::size_t>(o.last_frame - o.first_frame + 1);
  e.varying = varying;
  std::uint64_t bytes = 2048;
  for (const auto& m : p.meshes) bytes += mesh_bytes(library.templates[m.template_id].at(o.lod).size()) + 600;
  if (o.form == GltfForm::Instanced) {
    e.nodes = p.meshes.size();
    bytes += 28ull * e.instances + 400ull * e.meshes;
  } else {
    e.nodes = nodes.size();
    // Per node: its keyframes, and about 560 bytes of JSON (node, two samplers, channels, accessors, views);
    // a node that comes and goes has a third channel, of scale.
    bytes += e.nodes * (28ull * e.frames + 560ull) + varying * (12ull * e.frames + 250ull) + 4ull * e.frames;
  }
  if (o.camera) bytes += 600 + (o.form == GltfForm::Animated ? 28ull * e.frames + 300 : 0);
  e.bytes = bytes;
  return e;
}

std::size_t count_varying(const NodeUnion& u, std::size_t frames) {
  return static_cast<std::size_t>(
      std::count_if(u.frames_present.begin(), u.frames_present.end(), [&](std::uint32_t n) { return n < frames; }));
}

}  // namespace

GltfEstimate estimate_glb(const MoleculeLibrary& library, const FrameSource& source, const GltfOptions& o,
                          const InstanceColour& colour) {
  if (o.form == GltfForm::Animated) {
    NodeUnion u = collect_nodes(source, o.first_frame, o.last_frame);
    return estimate_for(library, u.nodes, u.most, count_varying(u, static_cast<std::size_t>(o.last_frame - o.first_frame + 1)),
                        o, colour);
  }
  Frame f;
  source(o.first_frame, f);
  return estimate_for(library, f, f.size(), 0, o, colour);
}

void check_glb_fits(const GltfEstimate& e, const GltfOptions& o) {
  if (o.form == GltfForm::Instanced && e.frames != 1)
    throw InputError({}, fmt::format("the instanced glTF form holds one static frame, and {} frames were asked for: add "
                                     "--animated for one keyframe per frame, or give a single frame",
                                     e.frames));
  if (o.form == GltfForm::Animated && e.nodes > o.max_animated_nodes)
    throw InputError({}, fmt::format("{}: too many for the animated glTF form (at most {} nodes, one per instance; "
                                     "viewers slow to a crawl beyond that). Export one static frame in the instanced "
                                     "form (drop --animated; EXT_mesh_gpu_instancing handles millions), or a smaller scene",
                                     e.summary(), with_commas(o.max_animated_nodes)));
  if (e.bytes > o.max_bytes)
    throw InputError({}, fmt::format("{}: larger than the {} allowed for one GLB file. {}", e.summary(), megabytes(o.max_bytes),
                                     o.form == GltfForm::Animated
                                         ? "Use fewer frames (--frames A:B), or one static frame in the instanced form "
                                           "(drop --animated)"
                                         : "Use a coarser --lod (beads or blob), or --format csv for the transforms only"));
}

void write_glb(const std::filesystem::path& path, const MoleculeLibrary& library, const FrameSource& source,
               const GltfOptions& o, const InstanceColour& colour) {
  const bool animated = o.form == GltfForm::Animated;
  const auto frames = static_cast<std::size_t>(o.last_frame - o.first_frame + 1);
  // The instances of the file: those of the one frame, or (animated) every one seen in any frame.
  NodeUnion u;
  if (animated) {
    u = collect_nodes(source, o.first_frame, o.last_frame);
  } else {
    source(o.first_frame, u.nodes);
    u.most = u.nodes.size();
  }
  const Frame& first = u.nodes;
  GltfEstimate e = estimate_for(library, first, u.most, animated ? count_varying(u, frames) : 0, o, colour);
  check_glb_fits(e, o);
  Plan p = plan(library, first, colour);
  GlbBuilder g;
  for (const Vec3& c : p.colours)
    g.materials.push_back(fmt::format(
        R"({{"pbrMetallicRoughness":{{"baseColorFactor":[{},{},{},1],"metallicFactor":0,"roughnessFactor":0.6}}}})", c.x, c.y,
        c.z));
  for (std::size_t m = 0; m < p.meshes.size(); ++m) {
    const auto& mesh = p.meshes[m];
    const MoleculeTemplate& t = library.templates[mesh.template_id];
    add_mesh(g, t, o.lod, mesh.colour, json_escape(fmt::format("{} {} {}", t.name, lod_name(o.lod), mesh.colour)));
  }
  if (!animated) {
    g.extensions_used.push_back("EXT_mesh_gpu_instancing");
    for (std::size_t m = 0; m < p.meshes.size(); ++m) {
      const auto& members = p.meshes[m].members;
      std::vector<float> tr, rot;
      tr.reserve(members.size() * 3);
      rot.reserve(members.size() * 4);
      for (std::uint32_t k : members) {
        Transform x = first.transform(k);
        Vec3 q = to_gltf(x.position);
        tr.insert(tr.end(), {q.x, q.y, q.z});
        auto r = to_gltf_xyzw(x.rotation);
        rot.insert(rot.end(), r.begin(), r.end());
      }
      std::size_t ta = g.accessor(g.view(tr.data(), tr.size() * 4), kFloat, members.size(), "VEC3");
      std::size_t ra = g.accessor(g.view(rot.data(), rot.size() * 4), kFloat, members.size(), "VEC4");
      g.scene_nodes.push_back(std::to_string(g.nodes.size()));
      g.nodes.push_back(fmt::format(
          R"({{"name":"{} x{}","mesh":{},"extensions":{{"EXT_mesh_gpu_instancing":{{"attributes":{{"TRANSLATION":{},"ROTATION":{}}}}}}}}})",
          json_escape(library.templates[p.meshes[m].template_id].name), members.size(), m, ta, ra));
    }
    if (o.camera) add_camera(g, o, frames, 0, false);
  } else {
    const std::size_t n = first.size();
    std::vector<float> tr(n * frames * 3), rot(n * frames * 4);  // node-major: all frames of node 0 first
    std::vector<char> present(n * frames, 0);
    Frame f;
    for (std::size_t fi = 0; fi < frames; ++fi) {
      auto frame = o.first_frame + static_cast<std::int64_t>(fi);
      source(frame, f);
      std::vector<std::uint32_t> node = match_nodes(f, u.node_of, nullptr, frame);
      for (std::size_t k = 0; k < f.size(); ++k) {
        std::size_t at = node[k] * frames + fi;
        Transform x = f.transform(k);
        Vec3 q = to_gltf(x.position);
        tr[at * 3 + 0] = q.x, tr[at * 3 + 1] = q.y, tr[at * 3 + 2] = q.z;
        auto r = to_gltf_xyzw(x.rotation);
        std::memcpy(&rot[at * 4], r.data(), 16);
        present[at] = 1;
      }
    }
    // Where a node is absent (a dimer not yet grown, or gone), it holds its nearest pose (the one
    // before, else the first after) at scale 0, so it neither flies in from the origin nor shows.
    std::vector<std::size_t> varying_index(n, SIZE_MAX);
    std::vector<float> scale;
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t base = k * frames, known = SIZE_MAX;
      for (std::size_t fi = 0; fi < frames && known == SIZE_MAX; ++fi)
        if (present[base + fi]) known = fi;
      TUBULE_CHECK(known != SIZE_MAX);
      for (std::size_t fi = 0; fi < frames; ++fi) {
        if (present[base + fi]) {
          known = fi;
        } else {
          std::memcpy(&tr[(base + fi) * 3], &tr[(base + known) * 3], 12);
          std::memcpy(&rot[(base + fi) * 4], &rot[(base + known) * 4], 16);
        }
        if (fi > 0) same_hemisphere(&rot[(base + fi - 1) * 4], &rot[(base + fi) * 4]);
      }
      if (u.frames_present[k] < frames) {
        varying_index[k] = scale.size() / (3 * frames);
        for (std::size_t fi = 0; fi < frames; ++fi) {
          float v = present[base + fi] ? 1.0f : 0.0f;
          scale.insert(scale.end(), {v, v, v});
        }
      }
    }
    std::vector<float> times(frames);
    for (std::size_t fi = 0; fi < frames; ++fi) times[fi] = static_cast<float>((o.first_frame + static_cast<double>(fi)) / o.fps);
    std::size_t time_acc = g.accessor(g.view(times.data(), times.size() * 4), kFloat, frames, "SCALAR",
                                      fmt::format(R"(,"min":[{}],"max":[{}])", times.front(), times.back()));
    // One view for all translations, one for all rotations and one for the scales of the nodes that
    // come and go; an accessor per node into each.
    std::size_t tv = g.view(tr.data(), tr.size() * 4), rv = g.view(rot.data(), rot.size() * 4);
    std::size_t sv = scale.empty() ? 0 : g.view(scale.data(), scale.size() * 4);
    for (std::size_t k = 0; k < n; ++k) {
      std::size_t ta = g.accessor(tv, kFloat, frames, "VEC3", fmt::format(R"(,"byteOffset":{})", k * frames * 12));
      std::size_t ra = g.accessor(rv, kFloat, frames, "VEC4", fmt::format(R"(,"byteOffset":{})", k * frames * 16));
      const float* t0 = &tr[k * frames * 3];
      const float* r0 = &rot[k * frames * 4];
      std::size_t node = g.nodes.size();
      g.scene_nodes.push_back(std::to_string(node));
      std::string name = first.mt[k] >= 0 ? fmt::format("{} mt {} pf {} row {}", library.templates[first.template_id[k]].name,
                                                       first.mt[k], first.pf[k], first.row[k])
                                          : fmt::format("{} {}", library.templates[first.template_id[k]].name, k);
      g.nodes.push_back(fmt::format(R"({{"name":"{}","mesh":{},"translation":[{},{},{}],"rotation":[{},{},{},{}]{}}})",
                                    json_escape(name), p.mesh_of[k], t0[0], t0[1], t0[2], r0[0], r0[1], r0[2], r0[3],
                                    present[k * frames] ? "" : R"(,"scale":[0,0,0])"));
      std::size_t s = g.samplers.size();
      g.samplers.push_back(fmt::format(R"({{"input":{},"output":{},"interpolation":"LINEAR"}})", time_acc, ta));
      g.samplers.push_back(fmt::format(R"({{"input":{},"output":{},"interpolation":"LINEAR"}})", time_acc, ra));
      g.channels.push_back(fmt::format(R"({{"sampler":{},"target":{{"node":{},"path":"translation"}}}})", s, node));
      g.channels.push_back(fmt::format(R"({{"sampler":{},"target":{{"node":{},"path":"rotation"}}}})", s + 1, node));
      if (varying_index[k] != SIZE_MAX) {
        std::size_t sa = g.accessor(sv, kFloat, frames, "VEC3", fmt::format(R"(,"byteOffset":{})", varying_index[k] * frames * 12));
        g.samplers.push_back(fmt::format(R"({{"input":{},"output":{},"interpolation":"STEP"}})", time_acc, sa));
        g.channels.push_back(fmt::format(R"({{"sampler":{},"target":{{"node":{},"path":"scale"}}}})", s + 2, node));
      }
    }
    if (o.camera) add_camera(g, o, frames, time_acc, true);
  }
  std::string extras = fmt::format(R"J({{"unit":"nm","up":"+y, scene +z","instances":{},"nodes":{},"frames":{},"fps":{},"first_frame":{},"lod":"{}"}})J",
                                   e.instances, e.nodes, e.frames, o.fps, o.first_frame, lod_name(o.lod));
  write_file_atomically(path, [&](std::ostream& out) { g.write(out, extras); });
}

}  // namespace tubule
