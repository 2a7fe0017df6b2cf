#include "export/instance_csv.h"

#include "core/atomic_file.h"

#include <fmt/format.h>

namespace tubule {

void write_instance_csv(const Frame& f, std::ostream& out) {
  out << "mt,pf,row,subunit,x_nm,y_nm,z_nm,qw,qx,qy,qz,phase,nucleotide\n";
  fmt::memory_buffer buf;
  for (std::size_t k = 0; k < f.size(); ++k) {
    buf.clear();
    fmt::format_to(std::back_inserter(buf), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", f.mt[k], f.pf[k], f.row[k],
                   subunit_name(f.subunit[k]), f.px[k], f.py[k], f.pz[k], f.qw[k], f.qx[k], f.qy[k], f.qz[k],
                   phase_name(f.phase[k]), nucleotide_name(f.nucleotide[k]));
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  }
}

void write_instance_csv_file(const Frame& frame, const std::filesystem::path& path) {
  write_file_atomically(path, [&](std::ostream& out) { write_instance_csv(frame, out); });
}

}  // namespace tubule
