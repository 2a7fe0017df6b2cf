// fuzz_mask: a voxel mask file -> load_mask (read_mask_tiff through libtiff, or read_mask_raw) as a
// scene's [cell.compartment] kind = "mask" does, then the Compartment built from it.
// Input layout: byte 0 selects (bits 0-1: label 0 = binary mask, 1..3 = that label of a label image;
// bit 2: raw instead of TIFF); for raw, bytes 1 and 2 give size_x - 1 and size_y - 1 (size_z follows
// from the length, or is 1 when it does not divide); the rest is the file, written to a scratch file.
// InputError is the documented answer to bad input; anything else escaping, or a crash, is a finding.
#include "core/error.h"
#include "fiber/compartment.h"
#include "fiber/voxel_mask.h"
#include "fuzz_common.h"

#include <cstdint>

namespace {
volatile std::size_t g_sink;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t select = data[0];
  tubule::MaskParams params;
  params.label = select & 3;
  params.voxel_x_um = 0.5;
  params.voxel_y_um = 0.25;
  params.voxel_z_um = 1.0;
  params.origin_x_um = -3.0;
  std::size_t skip = 1;
  if (select & 4) {
    if (size < 3) return 0;
    params.format = tubule::MaskFormat::Raw;
    params.size_x = std::int64_t{data[1]} + 1;
    params.size_y = std::int64_t{data[2]} + 1;
    skip = 3;
    const auto bytes = static_cast<std::int64_t>(size - skip), plane = params.size_x * params.size_y;
    params.size_z = bytes > 0 && bytes % plane == 0 ? bytes / plane : 1;
  }
  params.path = tubule::fuzz::write_scratch(data + skip, size - skip, (select & 4) ? ".raw" : ".tif").string();
  try {
    tubule::Compartment c = tubule::make_compartment(params, {});
    const tubule::Aabb box = c.bounds();
    std::size_t inside = 0;
    for (int k = 0; k <= 8; ++k) {
      const double f = k / 8.0;
      const tubule::DVec3 p = box.lo + f * (box.hi - box.lo);
      inside += c.contains(p) + c.contains(p, 300.0);
    }
    g_sink = inside + c.describe().size();
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
  }
  return 0;
}
