// Writes the synthetic example mask (a flattened cell with a nucleus; not a microscope image):
//   tubule_make_cell_mask tests/data/cell-mask.tif
// The test FiberMask.StoredExampleMaskIsTheSyntheticOne checks the stored file equals this output.
#include "core/error.h"
#include "fiber/voxel_mask.h"

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT.tif\n", argv[0]);
    return 2;
  }
  try {
    tubule::write_mask_tiff(tubule::synthetic_cell_mask(64, 48, 12), argv[1]);
  } catch (const tubule::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
