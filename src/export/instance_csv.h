// The instance CSV (DESIGN.md): one row per instance of a frame,
//   mt,pf,row,subunit,x_nm,y_nm,z_nm,qw,qx,qy,qz,phase,nucleotide
// with -1 for identities that do not apply, subunit alpha|beta|none, phase free|cap|assembled,
// nucleotide gtp|gdp|none. Floats are written with the shortest text that reads back exactly.
#pragma once

#include "anim/frame.h"

#include <filesystem>
#include <ostream>

namespace tubule {

void write_instance_csv(const Frame& frame, std::ostream& out);
void write_instance_csv_file(const Frame& frame, const std::filesystem::path& path);  // atomic

}  // namespace tubule
