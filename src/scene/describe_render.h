// The schema of [molecule], [render] and [camera] (render_params.h), included by describe.h.
#pragma once

#include "scene/render_params.h"

#include <span>

namespace tubule {

inline constexpr EnumName<ToneMap> kToneMapNames[] = {
    {ToneMap::None, "none"}, {ToneMap::Reinhard, "reinhard"}, {ToneMap::Filmic, "filmic"}};
inline constexpr EnumName<Lens> kLensNames[] = {{Lens::Pinhole, "pinhole"}, {Lens::ThinLens, "thin_lens"}};

template <class V>
void describe(V& v, MoleculeParams& p) {
  group(v, "structure");
  v.field({"structure", "", "PDB or mmCIF file of the alpha/beta dimer (\"\" = the built-in coarse tubulin); "
                            "looked up as given, beside the scene, then in $TUBULE_DATA_DIR"},
          p.structure);
  v.field({"alpha_chain", "", "chain id of alpha-tubulin in `structure`"}, p.alpha_chain);
  v.field({"beta_chain", "", "chain id of beta-tubulin in `structure`"}, p.beta_chain);
  v.field({"rotate_x_deg", "deg", "override rotation after automatic alignment, about the radial axis", -360, 360},
          p.rotate_x_deg);
  v.field({"rotate_y_deg", "deg", "then about the lateral axis", -360, 360}, p.rotate_y_deg);
  v.field({"rotate_z_deg", "deg", "then about the protofilament axis", -360, 360}, p.rotate_z_deg);
  group(v, "levels of detail");
  v.field({"lod_residues_below_px", "px", "molecules smaller than this on screen show residues instead of atoms", 0, 1e5},
          p.lod_residues_below_px);
  v.field({"lod_beads_below_px", "px", "below this: a few tens of beads", 0, 1e5}, p.lod_beads_below_px);
  v.field({"lod_blob_below_px", "px", "below this: one blob per molecule", 0, 1e5}, p.lod_blob_below_px);
  v.field({"lod_tube_below_px", "px", "below this, assembled microtubule stretches are drawn as a tube", 0, 1e5},
          p.lod_tube_below_px);
  v.field({"tube_min_width_px", "px",
           "tubes thinner than this on screen are drawn this wide, their shading weighted by the share their true "
           "width covers, so that one sample per pixel shows lines rather than dots; 0 draws the true width",
           0, 64},
          p.tube_min_width_px);
}

template <class V>
void describe(V& v, RenderParams& p) {
  group(v, "image");
  v.field({"width", "px", "image width (tubule render --size overrides)", 2, 16384}, p.width);
  v.field({"height", "px", "image height", 2, 16384}, p.height);
  v.field({"spp", "", "samples per pixel (--spp overrides)", 1, 65536}, p.spp);
  group(v, "effects", "ambient occlusion");
  v.field({"ao", "", "ray-traced ambient occlusion"}, p.ao);
  v.field({"ao_rays", "", "occlusion rays per sample", 1, 64}, p.ao_rays);
  v.field({"ao_distance_nm", "nm", "how far occluders count", 0.01, 1e6}, p.ao_distance_nm);
  v.field({"ao_strength", "", "darkening of a fully occluded point (0 = none)", 0, 1}, p.ao_strength);
  group(v, "effects", "fog");
  v.field({"fog", "", "distance fog towards the background colour"}, p.fog);
  v.field({"fog_start_nm", "nm", "fog begins this far beyond the focus distance", 0, 1e9}, p.fog_start_nm);
  v.field({"fog_density_per_um", "1/um", "fog extinction per micrometre beyond its start", 0, 1e6},
          p.fog_density_per_um);
  group(v, "effects", "depth of field");
  v.field({"depth_of_field", "", "thin-lens depth of field (with camera.lens = \"thin_lens\")"}, p.depth_of_field);
  group(v, "effects", "motion blur");
  v.field({"motion_blur", "", "blur instances along their motion over the shutter interval"}, p.motion_blur);
  v.field({"shutter", "", "shutter open time as a fraction of the frame interval", 0, 1}, p.shutter);
  group(v, "effects", "bloom and highlight");
  v.field({"bloom", "", "glow around highlighted instances"}, p.bloom);
  v.field({"highlight", "", "instances to highlight: words among alpha, beta, gtp, gdp, free, cap, assembled, "
                            "seam, \"protofilament N\", \"mt N\", \"row N\" (all must hold); \"\" = none"},
          p.highlight);
  v.field({"show", "", "instances to draw, in the words of highlight (all must hold), e.g. \"pf 0 row 0\" for one "
                       "dimer or \"pf 0\" for one protofilament; \"\" = all"},
          p.show);
  v.field({"bloom_strength", "", "brightness of the glow", 0, 100}, p.bloom_strength);
  v.field({"bloom_radius_px", "px", "radius of the glow at 1080 lines (scales with the height)", 0, 500},
          p.bloom_radius_px);
  v.field({"highlight_whiten", "", "how far highlighted instances turn white: 0 = their own colours, 1 = white "
                                   "(the paper's Fig. 3f seam line)", 0, 1},
          p.highlight_whiten);
  group(v, "colours", "multi-scale colouring");
  v.field({"colour_blend_start_nm", "nm", "camera distance where molecule colours start to merge into one tone "
                                          "per microtubule", 0, 1e9},
          p.colour_blend_start_nm);
  v.field({"colour_blend_end_nm", "nm", "distance beyond which each microtubule has one tone", 0, 1e9},
          p.colour_blend_end_nm);
  group(v, "colours", "background");
  v.field({"background_r", "", "background colour, linear red", 0, 100}, p.background_r);
  v.field({"background_g", "", "background colour, linear green", 0, 100}, p.background_g);
  v.field({"background_b", "", "background colour, linear blue", 0, 100}, p.background_b);
  v.field({"transparent_background", "",
           "PNG frames get an alpha channel with the background transparent, for compositing: alpha is each "
           "pixel's coverage (the fog fades to transparent; bloom's glow keeps its brightest channel as alpha). "
           "An MP4 (--video) has no alpha and shows the background; the viewer shows the picture over a checkerboard"},
          p.transparent_background);
  group(v, "effects", "tone mapping");
  v.field({"exposure", "", "multiplies the linear image before tone mapping", 0, 1e4}, p.exposure);
  v.choice({"tone_map", "", "tone mapping from linear light to the display"}, p.tone_map, std::span(kToneMapNames));
}

// The keys of a view that a camera-path key and a bookmark share (same names in both structs).
template <class V, class View>
void describe_view(V& v, View& k) {
  v.field({"position_x_nm", "nm", "camera position", -kMaxPlaceNm, kMaxPlaceNm}, k.position_x_nm);
  v.field({"position_y_nm", "nm", "", -kMaxPlaceNm, kMaxPlaceNm}, k.position_y_nm);
  v.field({"position_z_nm", "nm", "", -kMaxPlaceNm, kMaxPlaceNm}, k.position_z_nm);
  v.field({"target_x_nm", "nm", "point looked at", -kMaxPlaceNm, kMaxPlaceNm}, k.target_x_nm);
  v.field({"target_y_nm", "nm", "", -kMaxPlaceNm, kMaxPlaceNm}, k.target_y_nm);
  v.field({"target_z_nm", "nm", "", -kMaxPlaceNm, kMaxPlaceNm}, k.target_z_nm);
  v.field({"up_x", "", "up direction (need not be unit or exactly perpendicular)", -1e6, 1e6}, k.up_x);
  v.field({"up_y", "", "", -1e6, 1e6}, k.up_y);
  v.field({"up_z", "", "", -1e6, 1e6}, k.up_z);
  v.field({"fov_deg", "deg", "vertical field of view", 0.01, 179}, k.fov_deg);
}

template <class V>
void describe(V& v, CameraKey& k) {
  v.field({"t_s", "s", "time of this key", 0, kMaxTimeS}, k.t_s);
  describe_view(v, k);
  v.field({"focus_nm", "nm", "focus distance (0 = distance to the target)", 0, kMaxPlaceNm}, k.focus_nm);
  v.field({"aperture_nm", "nm", "lens radius (thin lens)", 0, kMaxPlaceNm}, k.aperture_nm);
}

template <class V>
void describe(V& v, CameraBookmark& b) {
  v.field({"name", "", "what the view shows"}, b.name);
  describe_view(v, b);
}

template <class V>
void describe(V& v, CameraParams& p) {
  group(v, "framing");
  v.choice({"lens", "", "camera model"}, p.lens, std::span(kLensNames));
  v.field({"azimuth_deg", "deg", "without keys: direction the scene is framed from, about +z", -1e6, 1e6},
          p.azimuth_deg);
  v.field({"elevation_deg", "deg", "without keys: height above the horizon", -90, 90}, p.elevation_deg);
  v.field({"distance_scale", "", "without keys: multiplies the distance that just frames the scene", 0.001, 1e6},
          p.distance_scale);
  v.field({"fov_deg", "deg", "without keys: vertical field of view", 0.01, 179}, p.fov_deg);
  v.field({"focus_nm", "nm", "without keys: focus distance (0 = distance to the scene centre)", 0, kMaxPlaceNm}, p.focus_nm);
  v.field({"aperture_nm", "nm", "without keys: lens radius (thin lens)", 0, kMaxPlaceNm}, p.aperture_nm);
  group(v, "path");
  v.table_array({"key", "", "camera path: keys of position, target, up, field of view, focus and aperture, "
                            "interpolated smoothly (Catmull-Rom) in time order"},
                p.key);
  group(v, "follow");
  v.field({"follow_microtubule", "",
           "the camera moves with this microtubule's plus end (its index, from 0), by the end's displacement since "
           "follow_from_s; -1: it does not move",
           -1, 1e9},
          p.follow_microtubule);
  v.field({"follow_from_s", "s", "the time at which the camera is where its keys (or the framing) put it", 0, kMaxTimeS},
          p.follow_from_s);
  v.field({"follow_smoothing_s", "s",
           "the followed end's position is averaged over this window about each time, so the camera eases "
           "through a catastrophe or a rescue instead of jerking",
           0, 1000},
          p.follow_smoothing_s);
  group(v, "bookmarks");
  v.table_array({"bookmark", "",
                 "named views to return to (the viewer's bookmarks, keys 1-9; `tubule render "
                 "--view NAME`); they do not move the camera by themselves"},
                p.bookmark);
}

}  // namespace tubule
