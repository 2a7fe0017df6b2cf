// PDB and mmCIF export of a lattice frame (src/export/structure_writer.h): fixed columns, hybrid-36
// beyond the PDB's limits, and a read-back through gemmi (molecule/structure.h), the reader PyMOL-
// and ChimeraX-style tools share conventions with.
#include "export/structure_writer.h"
#include "lattice/lattice_place.h"
#include "molecule/structure.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tubule {
namespace {

Frame lattice_frame(double length_nm, DVec3 dir = {0, 0, 1}) {
  LatticeSpec spec;
  spec.noise_amplitude_nm = 0.0;
  MicrotubuleLattice lat(derive_lattice(spec), length_nm);
  Fiber fiber = Fiber::straight({0, 0, 0}, dir, length_nm);
  Frame f;
  f.resize(2 * lat.size());
  place_lattice(lat, fiber, {}, 0, f, 0);
  return f;
}

std::filesystem::path temp_file(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

TEST(StructureWriter, Hybrid36) {
  EXPECT_EQ(hybrid36(5, 1), "    1");
  EXPECT_EQ(hybrid36(5, 99999), "99999");
  EXPECT_EQ(hybrid36(5, 100000), "A0000");
  EXPECT_EQ(hybrid36(5, 100001), "A0001");
  EXPECT_EQ(hybrid36(4, 9999), "9999");
  EXPECT_EQ(hybrid36(4, 10000), "A000");
  EXPECT_EQ(hybrid36(4, 10035), "A00Z");
  EXPECT_EQ(hybrid36(4, 10000 + 26 * 36 * 36 * 36 - 1), "ZZZZ");
  EXPECT_EQ(hybrid36(4, 10000 + 26 * 36 * 36 * 36), "a000");
  EXPECT_EQ(hybrid36(4, 2436111), "zzzz");
  EXPECT_EQ(hybrid36(5, 87440031), "zzzzz");
  try {
    hybrid36(4, 2436112, "residue number");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mmCIF"), std::string::npos) << e.what();
  }
}

TEST(StructureWriter, PdbColumns) {
  Frame f = lattice_frame(60.0);
  std::ostringstream out;
  write_structure_pdb(f, out);
  std::istringstream in(out.str());
  std::string line;
  int atoms = 0, ters = 0;
  while (std::getline(in, line)) {
    if (line.rfind("TER", 0) == 0) ++ters;
    if (line.rfind("ATOM  ", 0) != 0) continue;
    ++atoms;
    ASSERT_EQ(line.size(), 78u) << line;
    EXPECT_EQ(line.substr(12, 4), " CA ");
    std::string res = line.substr(17, 3);
    EXPECT_TRUE(res == "TUA" || res == "TUB") << line;
    char chain = line[21];
    EXPECT_TRUE(chain >= 'A' && chain <= 'M') << line;
    int seq = std::stoi(line.substr(22, 4));
    EXPECT_EQ(seq % 2, res == "TUA" ? 1 : 0) << line;
    double x = std::stod(line.substr(30, 8)), z = std::stod(line.substr(46, 8));
    EXPECT_NEAR(std::hypot(x, std::stod(line.substr(38, 8))), 109.0, 0.01) << line;  // Angstrom
    EXPECT_GT(z, 0.0);
    EXPECT_EQ(line.substr(76, 2), " C");
  }
  EXPECT_EQ(atoms, static_cast<int>(f.size()));
  EXPECT_EQ(ters, 13);  // one chain per protofilament
}

TEST(StructureWriter, GemmiReadsPdbAndCif) {
  Frame f = lattice_frame(120.0, {1, 1, 0});
  for (StructureFormat format : {StructureFormat::Pdb, StructureFormat::Cif}) {
    auto path = temp_file(format == StructureFormat::Pdb ? "tubule_lattice.pdb" : "tubule_lattice.cif");
    write_structure_file(f, path, format);
    Structure s = read_structure(path);
    ASSERT_EQ(s.chains.size(), 13u);
    std::size_t total = 0;
    for (const StructureChain& c : s.chains) {
      total += c.atoms.size();
      ASSERT_EQ(c.name.size(), 1u);
      int pf = c.name[0] - 'A';
      // Every atom of the chain is one monomer of that protofilament, at its frame position.
      for (const StructureAtom& a : c.atoms) {
        const StructureResidue& r = c.residues[static_cast<std::size_t>(a.residue)];
        int row = (r.seq_num - 1) / 2;
        bool beta = r.seq_num % 2 == 0;
        EXPECT_EQ(r.name, beta ? "TUB" : "TUA");
        bool found = false;
        for (std::size_t k = 0; k < f.size(); ++k) {
          if (f.pf[k] == pf && f.row[k] == row && (f.subunit[k] == Subunit::Beta) == beta) {
            EXPECT_LT(glm::distance(a.position_nm, f.position(k)), 1e-3f);
            found = true;
          }
        }
        EXPECT_TRUE(found) << c.name << " " << r.seq_num;
      }
    }
    EXPECT_EQ(total, f.size());
  }
}

// PyMOL itself (installed by scripts/install-deps.sh; skipped where absent) opens both files with every
// monomer, the protofilament chains and the alpha/beta residue names.
TEST(StructureWriter, PymolOpensPdbAndCif) {
  if (std::system("PATH=/usr/bin:/bin:$PATH command -v pymol > /dev/null 2>&1") != 0) GTEST_SKIP() << "pymol not installed";
  Frame f = lattice_frame(100.0);
  auto pdb = temp_file("tubule_pymol_pdb.pdb"), cif = temp_file("tubule_pymol_cif.cif");
  write_structure_file(f, pdb, StructureFormat::Pdb);
  write_structure_file(f, cif, StructureFormat::Cif);
  // The Debian wrapper runs `python3 -m pymol`: put the system python first.
  std::string cmd = "PATH=/usr/bin:/bin:$PATH pymol -cq " + pdb.string() + " " + cif.string() +
                    " -d 'for o in cmd.get_object_list(): print(\"OBJ\", o, cmd.count_atoms(o), "
                    "cmd.count_atoms(o + \" and resn TUB\"), \"\".join(cmd.get_chains(o)))' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  std::string want = fmt::format("{} {} ABCDEFGHIJKLM", f.size(), f.size() / 2);
  EXPECT_NE(out.find("OBJ tubule_pymol_pdb " + want), std::string::npos) << out;
  EXPECT_NE(out.find("OBJ tubule_pymol_cif " + want), std::string::npos) << out;
  EXPECT_EQ(out.find("Error"), std::string::npos) << out;
}

TEST(StructureWriter, LargeMicrotubuleUsesHybrid36AndStaysReadable) {
  // 45 um: 144k monomers (serials past 99999), rows past 4999 (residues past 9999), and coordinates
  // past 9999.999 A along x (written with fewer decimals).
  Frame f = lattice_frame(45000.0, {1, 0, 0});
  ASSERT_GT(f.size(), 100000u);
  auto path = temp_file("tubule_lattice_large.pdb");
  write_structure_file(f, path, StructureFormat::Pdb);
  std::ifstream in(path);
  std::string line;
  bool saw_h36_serial = false, saw_h36_residue = false;
  while (std::getline(in, line)) {
    if (line.rfind("ATOM  ", 0) != 0) continue;
    ASSERT_EQ(line.size(), 78u) << line;
    if (std::isalpha(static_cast<unsigned char>(line[6]))) saw_h36_serial = true;
    if (std::isalpha(static_cast<unsigned char>(line[22]))) saw_h36_residue = true;
  }
  EXPECT_TRUE(saw_h36_serial);
  EXPECT_TRUE(saw_h36_residue);
  Structure s = read_structure(path);
  std::size_t total = 0;
  int max_seq = 0;
  float max_x = 0.0f;
  for (const StructureChain& c : s.chains) {
    total += c.atoms.size();
    for (const StructureResidue& r : c.residues) max_seq = std::max(max_seq, r.seq_num);
    for (const StructureAtom& a : c.atoms) max_x = std::max(max_x, a.position_nm.x);
  }
  EXPECT_EQ(total, f.size());
  int max_row = 0;
  for (std::size_t k = 0; k < f.size(); ++k) max_row = std::max(max_row, f.row[k]);
  EXPECT_EQ(max_seq, 2 * max_row + 2);  // hybrid-36 decoded back
  EXPECT_NEAR(max_x, 45000.0f, 5.0f);
}

}  // namespace
}  // namespace tubule
