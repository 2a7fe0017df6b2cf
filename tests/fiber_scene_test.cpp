// The fiber generator through scenes and the CLI: example scenes stay inside their compartments,
// determinism, the voxel mask files, and clear errors (file, line, key) for bad input.
#include "fiber/fiber_output.h"
#include "fiber/voxel_mask.h"
#include "model/model.h"
#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <tiffio.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace tubule {
namespace {

namespace fs = std::filesystem;

const char* const kFiberScenes[] = {"aster.toml", "spindle.toml", "cell-mask.toml"};

Model load(const std::string& name) { return build_model(read_scene_file(test::scenes_dir() / name).scene); }

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / "tubule_fiber_test";
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

// All messages of the InputError that `read` throws, joined.
template <class F>
std::string error_of(F&& read) {
  try {
    read();
  } catch (const InputError& e) {
    std::string all;
    for (const Diagnostic& d : e.diagnostics()) all += d.to_string() + "\n";
    return all;
  }
  return "";
}

TEST(FiberScenes, EveryPointOfEveryExampleFiberIsInsideItsCompartment) {
  for (const char* name : kFiberScenes) {
    Model m = load(name);
    ASSERT_TRUE(m.fibers) << name;
    const FiberNetwork& net = *m.fibers;
    EXPECT_GE(net.fibers.size(), static_cast<std::size_t>(m.scene.fibers->count) * 9 / 10) << name;
    EXPECT_TRUE(net.compartment.bounded()) << name;
    for (double t : {0.0, 2.5}) {
      for (const Fiber& rest : net.fibers) {
        Fiber f = rest.posed(t);
        EXPECT_GT(f.length_nm(), 1000.0) << name;
        for (double s = 0.0; s <= f.length_nm(); s += 20.0)
          ASSERT_TRUE(net.compartment.contains(f.sample(s).position_nm))
              << name << ": fiber " << f.id << " at s = " << s << " nm, t = " << t << " s is outside";
      }
    }
  }
}

TEST(FiberScenes, AsterHas100FibersFromOneCentrosome) {
  Model m = load("aster.toml");
  ASSERT_EQ(m.fibers->fibers.size(), 100u);
  const CentrosomeParams& c = std::get<CentrosomeParams>(m.scene.fibers->origin);
  DVec3 centre = DVec3(c.x_um, c.y_um, c.z_um) * 1000.0;
  for (const Fiber& f : m.fibers->fibers) {
    FiberSample x = f.sample(0.0);
    EXPECT_NEAR(glm::length(x.position_nm - centre), c.radius_um * 1000.0, 1e-6);
    EXPECT_GT(glm::dot(DVec3(x.tangent), glm::normalize(x.position_nm - centre)), 0.9);  // radial
  }
}

TEST(FiberScenes, SameSeedSameNetworkDifferentSeedDifferentNetwork) {
  for (const char* name : kFiberScenes) {
    Scene s = read_scene_file(test::scenes_dir() / name).scene;
    FiberNetwork a = *build_model(s).fibers, b = *build_model(s).fibers;
    s.scene.seed += 1;
    FiberNetwork c = *build_model(s).fibers;
    EXPECT_EQ(fibers_csv(a, 1.5, 100.0), fibers_csv(b, 1.5, 100.0)) << name;
    EXPECT_NE(fibers_csv(a, 1.5, 100.0), fibers_csv(c, 1.5, 100.0)) << name;
  }
}

TEST(FiberScenes, ScenesRoundTripThroughTheWriter) {
  for (const char* name : kFiberScenes) {
    Scene a = read_scene_file(test::scenes_dir() / name).scene;
    Scene b = read_scene_string(write_scene_string(a), (test::scenes_dir() / name).string()).scene;
    EXPECT_TRUE(a == b) << name;
  }
}

TEST(FiberMask, StoredExampleMaskIsTheSyntheticOne) {
  fs::path stored = test::source_dir() / "tests/data/cell-mask.tif";
  ASSERT_TRUE(fs::exists(stored));
  EXPECT_LT(fs::file_size(stored), 100000u);
  VoxelMask m = read_mask_tiff(stored), g = synthetic_cell_mask(64, 48, 12);
  EXPECT_EQ(m.size_x, 64);
  EXPECT_EQ(m.size_y, 48);
  EXPECT_EQ(m.size_z, 12);
  EXPECT_EQ(m.inside, g.inside);
  // A cell with a hole: the middle of the nucleus is outside, the cytoplasm beside it inside.
  EXPECT_FALSE(g.at(43, 24, 6));
  EXPECT_TRUE(g.at(20, 24, 6));
}

TEST(FiberMask, RawAndTiffReadTheSameVoxels) {
  VoxelMask g = synthetic_cell_mask(20, 16, 6);
  fs::path tif = temp_dir() / "m.tif", raw = temp_dir() / "m.raw";
  write_mask_tiff(g, tif);
  std::string bytes(g.inside.begin(), g.inside.end());
  write_text(raw, bytes);
  EXPECT_EQ(read_mask_tiff(tif).inside, g.inside);
  EXPECT_EQ(read_mask_raw(raw, 20, 16, 6).inside, g.inside);
}

// Writes g as a TIFF stack through libtiff directly, laid out as other software may write it: `bits`
// per sample (inside = the largest value), in strips or in tiles of `tile` x `tile` pixels (0: strips).
void write_tiff_as(const VoxelMask& g, const fs::path& path, int bits, std::uint32_t tile) {
  TIFF* tif = TIFFOpen(path.c_str(), "w");
  ASSERT_NE(tif, nullptr);
  const auto w = static_cast<std::uint32_t>(g.size_x), h = static_cast<std::uint32_t>(g.size_y);
  const std::uint32_t inside = bits == 32 ? 0xffffffffu : (1u << bits) - 1u;
  // Sample (x, y) of slice z into a row of `bits`-bit samples, in this machine's byte order.
  auto put = [&](unsigned char* row, std::uint32_t x, bool in) {
    std::uint32_t v = in ? inside : 0u;
    if (bits == 1)
      row[x / 8] = static_cast<unsigned char>(row[x / 8] | (v << (7 - x % 8)));
    else if (bits == 8)
      row[x] = static_cast<unsigned char>(v);
    else if (bits == 16) {
      auto v16 = static_cast<std::uint16_t>(v);
      std::memcpy(row + 2 * x, &v16, 2);
    } else
      std::memcpy(row + 4 * x, &v, 4);
  };
  for (std::int64_t z = 0; z < g.size_z; ++z) {
    TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(tif, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, bits);
    TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_DEFLATE);
    if (tile == 0) {
      TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, 5u);
      std::vector<unsigned char> row(static_cast<std::size_t>(TIFFScanlineSize(tif)));
      for (std::uint32_t y = 0; y < h; ++y) {
        std::fill(row.begin(), row.end(), 0);
        for (std::uint32_t x = 0; x < w; ++x) put(row.data(), x, g.at(x, y, z));
        ASSERT_GE(TIFFWriteScanline(tif, row.data(), y, 0), 0);
      }
    } else {
      TIFFSetField(tif, TIFFTAG_TILEWIDTH, tile);
      TIFFSetField(tif, TIFFTAG_TILELENGTH, tile);
      const auto row_bytes = static_cast<std::size_t>(TIFFTileRowSize(tif));
      std::vector<unsigned char> buf(static_cast<std::size_t>(TIFFTileSize(tif)));
      for (std::uint32_t y0 = 0; y0 < h; y0 += tile)
        for (std::uint32_t x0 = 0; x0 < w; x0 += tile) {
          std::fill(buf.begin(), buf.end(), 0);
          for (std::uint32_t ty = 0; ty < tile; ++ty)
            for (std::uint32_t tx = 0; tx < tile; ++tx)
              put(buf.data() + ty * row_bytes, tx, g.at(x0 + tx, y0 + ty, z));  // outside the image: 0
          ASSERT_GE(TIFFWriteTile(tif, buf.data(), x0, y0, 0, 0), 0);
        }
    }
    ASSERT_TRUE(TIFFWriteDirectory(tif));
  }
  TIFFClose(tif);
}

TEST(FiberMask, TiffsInTilesAndOfAnyIntegerDepthReadTheSameVoxels) {
  // 37 x 21 pixels: tiles of 16 overlap the right and bottom edges.
  const VoxelMask g = synthetic_cell_mask(37, 21, 4);
  struct Layout {
    int bits;
    std::uint32_t tile;
  };
  for (Layout l :
       {Layout{8, 16}, Layout{16, 0}, Layout{16, 32}, Layout{32, 0}, Layout{32, 16}, Layout{1, 0}, Layout{1, 16}}) {
    fs::path tif = temp_dir() / ("layout-" + std::to_string(l.bits) + "-" + std::to_string(l.tile) + ".tif");
    write_tiff_as(g, tif, l.bits, l.tile);
    VoxelMask m = read_mask_tiff(tif);
    EXPECT_EQ(m.size_x, 37);
    EXPECT_EQ(m.size_y, 21);
    EXPECT_EQ(m.size_z, 4);
    EXPECT_EQ(m.inside, g.inside) << l.bits << " bits, tiles of " << l.tile;
  }
}

TEST(FiberMask, ALabelImageGivesTheVoxelsOfTheLabelChosen) {
  // A segmentation's labels: 1 the cell (the synthetic mask), 2 scattered voxels outside it, 0 the rest.
  const VoxelMask cell = synthetic_cell_mask(20, 16, 6);
  std::string labels(cell.inside.size(), '\0');
  std::vector<std::uint8_t> second(cell.inside.size(), 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (cell.inside[i])
      labels[i] = 1;
    else if (i % 3 == 0)
      labels[i] = 2, second[i] = 1;
  }
  fs::path raw = temp_dir() / "labels.raw";
  write_text(raw, labels);
  EXPECT_EQ(read_mask_raw(raw, 20, 16, 6, 1).inside, cell.inside);
  EXPECT_EQ(read_mask_raw(raw, 20, 16, 6, 2).inside, second);
  // As a binary mask it is refused, with the way out named; a label it does not hold is its own error.
  EXPECT_NE(
      error_of([&] { read_mask_raw(raw, 20, 16, 6); }).find("or, as a label image, have one label chosen with 'label'"),
      std::string::npos);
  try {
    read_mask_raw(raw, 20, 16, 6, 7);
    ADD_FAILURE() << "label 7 was accepted";
  } catch (const MaskLabelMissing& e) {
    EXPECT_NE(e.diagnostics()[0].to_string().find("no voxel of the mask has the label 7: it holds the values 0, 1, 2"),
              std::string::npos)
        << e.diagnostics()[0].to_string();
  }
}

// A scene around a mask file, with its size as given.
std::string mask_scene(const std::string& path, const std::string& format, int sx, int sy, int sz) {
  return fmt::format(R"([cell.compartment]
kind = "mask"
path = "{}"
format = "{}"
size_x = {}
size_y = {}
size_z = {}
origin_x_um = -5.0
origin_y_um = -4.0
origin_z_um = -1.5

[fibers]
count = 5
max_length_um = 3.0
)",
                     path, format, sx, sy, sz);
}

TEST(FiberErrors, MaskProblemsNameTheSceneKeyAndTheMaskFile) {
  fs::path dir = temp_dir();
  write_mask_tiff(synthetic_cell_mask(20, 16, 6), dir / "good.tif");
  fs::path scene = dir / "scene.toml";
  // Relative path resolved against the scene's directory: reads fine.
  write_text(scene, mask_scene("good.tif", "tiff", 20, 16, 6));
  EXPECT_EQ(error_of([&] { build_model(read_scene_file(scene).scene); }), "");
  // Size disagrees with the file: error at the size key (line 6 = size_z), naming the mask.
  write_text(scene, mask_scene("good.tif", "tiff", 20, 16, 7));
  std::string e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find(scene.string() + ":7:10: 'cell.compartment.size_z' = 7 disagrees with the mask"), std::string::npos) << e;
  EXPECT_NE(e.find("good.tif"), std::string::npos) << e;
  // Unreadable (not a TIFF at all).
  write_text(dir / "junk.tif", "this is not an image");
  write_text(scene, mask_scene("junk.tif", "tiff", 0, 0, 0));
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find(scene.string() + ":3:8: 'cell.compartment.path' = \"junk.tif\""), std::string::npos) << e;
  EXPECT_NE(e.find("junk.tif: cannot read the mask as TIFF"), std::string::npos) << e;
  // A stack cut short (a copy interrupted): an error, not a thinner mask. Its first 7 pages are whole.
  {
    std::ifstream in(dir / "good.tif", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    write_text(dir / "cut.tif", bytes.substr(0, bytes.size() * 2 / 3));
  }
  write_text(scene, mask_scene("cut.tif", "tiff", 0, 0, 0));
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find("cut.tif: cannot read page "), std::string::npos) << e;
  EXPECT_NE(e.find("the file may be cut short"), std::string::npos) << e;
  // Missing file.
  write_text(scene, mask_scene("missing.tif", "tiff", 0, 0, 0));
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find("missing.tif: cannot open the mask file"), std::string::npos) << e;
  // Non-binary: three distinct values.
  VoxelMask grey = synthetic_cell_mask(20, 16, 6);
  std::string raw(grey.inside.begin(), grey.inside.end());
  raw[5] = 1;
  raw[500] = 37;
  raw[501] = 1;
  write_text(dir / "grey.raw", raw);
  write_text(scene, mask_scene("grey.raw", "raw", 20, 16, 6));
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find("'cell.compartment.path' = \"grey.raw\""), std::string::npos) << e;
  EXPECT_NE(e.find("mask is not binary"), std::string::npos) << e;
  EXPECT_NE(e.find("value 37"), std::string::npos) << e;
  // A label the mask does not hold: error at the label key (line 5, inserted after format).
  std::string labelled = mask_scene("grey.raw", "raw", 20, 16, 6);
  labelled.insert(labelled.find("size_x"), "label = 9\n");
  write_text(scene, labelled);
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find(scene.string() + ":5:9: 'cell.compartment.label' = 9: "), std::string::npos) << e;
  EXPECT_NE(e.find("no voxel of the mask has the label 9: it holds the values 0, 1, 37"), std::string::npos) << e;
  // One it holds: the scene reads (label 1 is the cell but voxel 500; 37 alone would leave the origin outside).
  labelled.replace(labelled.find("label = 9"), 9, "label = 1");
  write_text(scene, labelled);
  EXPECT_EQ(error_of([&] { read_scene_file(scene); }), "");
  // Raw file whose byte count disagrees with the size.
  write_text(scene, mask_scene("grey.raw", "raw", 20, 16, 5));
  e = error_of([&] { read_scene_file(scene); });
  EXPECT_NE(e.find(scene.string() + ":5:10: 'cell.compartment.size_x/y/z' = 20 x 16 x 5 voxels disagree"), std::string::npos)
      << e;
  // The library alone (no scene positions) names the file too.
  MaskParams mp;
  mp.path = (dir / "good.tif").string();
  mp.size_z = 9;
  e = error_of([&] { load_mask(mp, {}); });
  EXPECT_NE(e.find("good.tif: the mask is 20 x 16 x 6 voxels but the scene gives its size as 0 x 0 x 9"), std::string::npos)
      << e;
}

TEST(FiberErrors, OriginOutsideTheCompartmentIsReportedAtItsKey) {
  std::string toml = R"([cell.compartment]
kind = "cell"

[fibers]
count = 3

[fibers.origin]
kind = "centrosome"
x_um = 4.0
)";
  // (4, 0, 0) um is the centre of the default nucleus.
  std::string e = error_of([&] { read_scene_string(toml, "o.toml"); });
  EXPECT_NE(e.find("o.toml:9:8: 'fibers.origin.x_um': the origin at (4, 0, 0) um is outside the compartment, a cell"),
            std::string::npos)
      << e;
  std::string seeds = R"([fibers]
count = 2
[fibers.origin]
kind = "seeds"
[[fibers.origin.seed]]
x_um = 0.0
[[fibers.origin.seed]]
x_um = 90.0
[cell.compartment]
kind = "sphere"
radius_um = 10.0
)";
  e = error_of([&] { read_scene_string(seeds, "s.toml"); });
  EXPECT_NE(e.find("s.toml:8:8: 'fibers.origin.seed[1].x_um': the origin at (90, 0, 0) um is outside"), std::string::npos)
      << e;
}

TEST(FiberErrors, PersistenceLengthMustBePositive) {
  for (const char* value : {"0.0", "-5.0"}) {
    std::string toml = fmt::format("[fibers]\ncount = 3\npersistence_length_um = {}\n", value);
    std::string e = error_of([&] { read_scene_string(toml, "lp.toml"); });
    EXPECT_NE(e.find(fmt::format("lp.toml:3:25: 'fibers.persistence_length_um' = {} is out of range", std::stod(value))),
              std::string::npos)
        << e;
  }
  FiberNetworkParams p;
  p.persistence_length_um = 0.0;
  std::string e = error_of([&] { build_fiber_network(p, Compartment(), 1); });
  EXPECT_NE(e.find("'fibers.persistence_length_um' = 0 must be positive"), std::string::npos) << e;
}

TEST(FiberErrors, UnknownCompartmentKindSuggestsTheRightOne) {
  std::string e = error_of([&] { read_scene_string("[cell.compartment]\nkind = \"elipsoid\"\n[fibers]\n", "k.toml"); });
  EXPECT_NE(e.find("'cell.compartment.kind' = \"elipsoid\" is not known"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean \"ellipsoid\""), std::string::npos) << e;
}

using test::RunResult;
RunResult run(const std::string& args) { return test::run_tubule(args); }

TEST(FiberCli, WritesThePathsAndAThreeViewSvg) {
  fs::path csv = temp_dir() / "fibers.csv", svg = temp_dir() / "fibers.svg";
  RunResult r = run("fibers " + (test::scenes_dir() / "spindle.toml").string() + " -o " + csv.string() + " --svg " +
                    svg.string() + " --time 1.5 --step-nm 250");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "fiber,index,s_um,x_um,y_um,z_um");
  std::size_t rows = 0;
  double prev_s = -1.0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5) << line;
    double s = std::stod(line.substr(line.find(',', line.find(',') + 1) + 1));
    if (s > prev_s && prev_s >= 0.0) {
      EXPECT_LE(s - prev_s, 0.2501) << line;
    }
    prev_s = s;
  }
  EXPECT_GT(rows, 120u * 10u);
  std::ifstream sv(svg);
  std::string svg_text((std::istreambuf_iterator<char>(sv)), std::istreambuf_iterator<char>());
  EXPECT_EQ(svg_text.rfind("<svg", 0), 0u);
  EXPECT_EQ(std::count(svg_text.begin(), svg_text.end(), 'p') > 0, true);
  EXPECT_NE(svg_text.find("<ellipse"), std::string::npos);  // the compartment outline
  EXPECT_NE(svg_text.find("</svg>"), std::string::npos);
  // A scene without [fibers] is a clear error, not a crash.
  RunResult e = run("fibers " + (test::scenes_dir() / "sphere-pillar.toml").string() + " -o " + csv.string());
  EXPECT_EQ(e.status, 1) << e.output;
  EXPECT_NE(e.output.find("no [fibers] table"), std::string::npos) << e.output;
}

}  // namespace
}  // namespace tubule

namespace tubule {
namespace {

// `tubule fibers` says what persistence length the fibers have: the walk's own in free space, less
// where a compartment's walls bend them.
TEST(FibersCli, PrintsThePersistenceLengthMeasuredFromTheFibers) {
  namespace fs = std::filesystem;
  fs::path scene = fs::temp_directory_path() / "tubule_fibers_lp.toml", svg = fs::temp_directory_path() / "tubule_fibers_lp.svg";
  std::ofstream(scene) << "[scene]\nduration_s = 1.0\n\n[fibers]\ncount = 200\npersistence_length_um = 5.0\n"
                          "step_um = 0.5\nmax_length_um = 20.0\n";
  test::RunResult r = test::run_tubule("fibers " + scene.string() + " --svg " + svg.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::size_t at = r.output.find("persistence length measured from the fibers: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  double lp = std::stod(r.output.substr(at + 45));
  EXPECT_NEAR(lp, 5.0, 0.75) << r.output;
  test::RunResult cell = test::run_tubule("fibers " + (test::scenes_dir() / "fig01-cell.toml").string() + " --svg " + svg.string());
  at = cell.output.find("persistence length measured from the fibers: ");
  ASSERT_NE(at, std::string::npos) << cell.output;
  EXPECT_LT(std::stod(cell.output.substr(at + 45)), 15.0) << cell.output;  // 30 set: the cell's walls bend them
  fs::remove(scene);
  fs::remove(svg);
}

}  // namespace
}  // namespace tubule
