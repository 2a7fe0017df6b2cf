#include "fiber/voxel_mask.h"

#include "core/error.h"

#include <fmt/ranges.h>
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

namespace tubule {
namespace {

// libtiff reports problems through handlers; collect the first message per open file instead of
// letting libtiff print to stderr (per-file handlers, libtiff >= 4.5, so no global state changes).
int collect_message(TIFF*, void* user_data, const char* module, const char* fmt, va_list ap) {
  auto* out = static_cast<std::string*>(user_data);
  if (out->empty()) {
    char buf[512];
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    *out = module ? fmt::format("{}: {}", module, buf) : std::string(buf);
  }
  return 1;
}
int ignore_message(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffFile {
  TIFF* tif = nullptr;
  std::string message;
  TiffFile(const std::filesystem::path& path, const char* mode) {
    TIFFOpenOptions* opts = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(opts, collect_message, &message);
    TIFFOpenOptionsSetWarningHandlerExtR(opts, ignore_message, nullptr);
    tif = TIFFOpenExt(path.c_str(), mode, opts);
    TIFFOpenOptionsFree(opts);
  }
  ~TiffFile() {
    if (tif) TIFFClose(tif);
  }
  TiffFile(const TiffFile&) = delete;
  TiffFile& operator=(const TiffFile&) = delete;
};

// Turns the raw values into 0/1: with label 0, checking they are binary; else the voxels of the label.
void binarise(const std::filesystem::path& path, const std::vector<std::uint32_t>& values, std::uint32_t label,
              VoxelMask& mask) {
  mask.inside.assign(values.size(), 0);
  if (label != 0) {
    bool any = false;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (values[i] == label) mask.inside[i] = 1, any = true;
    if (any) return;
    std::vector<std::uint32_t> held;  // the distinct values, up to a dozen
    for (std::uint32_t v : values) {
      if (std::find(held.begin(), held.end(), v) == held.end()) held.push_back(v);
      if (held.size() > 12) break;
    }
    std::sort(held.begin(), held.end());
    throw MaskLabelMissing({path.string()},
                           fmt::format("no voxel of the mask has the label {}: it holds the values {}{}", label,
                                       fmt::join(held, ", "), held.size() > 12 ? " and more" : ""));
  }
  std::uint32_t fg = 0;
  std::size_t fg_at = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint32_t v = values[i];
    if (v == 0) continue;
    if (fg == 0) {
      fg = v;
      fg_at = i;
    } else if (v != fg) {
      auto voxel = [&](std::size_t k) {
        auto kk = static_cast<std::int64_t>(k);
        return fmt::format("({}, {}, {})", kk % mask.size_x, (kk / mask.size_x) % mask.size_y,
                           kk / (mask.size_x * mask.size_y));
      };
      throw InputError({path.string()},
                       fmt::format("mask is not binary: voxel {} (x, y, z) has value {} but voxel {} has {}; a mask "
                                   "may hold only 0 (outside) and one other value (inside), or, as a label image, "
                                   "have one label chosen with 'label'",
                                   voxel(i), v, voxel(fg_at), fg));
    }
    mask.inside[i] = 1;
  }
}

// A mask larger than this (1024^3 voxels) is refused before a page of it is read: its values take 5
// bytes a voxel while reading, and a cell needs far fewer (512 x 512 x 100 at 0.1-0.5 um).
constexpr std::uint64_t kMaxMaskVoxels = std::uint64_t{1} << 30;
// Deflate's limit is 1032:1 and LZW's a few thousand to one on uniform data; twice LZW's is room enough.
constexpr double kMaxCompressionRatio = 8192.0;

// Pixel x of a row of `bits`-bit samples (1, 8, 16 or 32; libtiff gives them in this machine's order).
std::uint32_t sample_at(const unsigned char* row, std::uint32_t x, std::uint16_t bits) {
  switch (bits) {
    case 1:
      return (row[x / 8] >> (7 - x % 8)) & 1u;
    case 8:
      return row[x];
    case 16: {
      std::uint16_t v;
      std::memcpy(&v, row + 2 * std::size_t{x}, 2);
      return v;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, row + 4 * std::size_t{x}, 4);
      return v;
    }
  }
}

// Reads the current page (w x h pixels) into out, x fastest, from its strips or its tiles (as
// microscopy software writes large images; tiles at the right and bottom edges are partly outside).
void read_page(TiffFile& f, const std::filesystem::path& path, std::int64_t page, std::uint32_t w, std::uint32_t h,
               std::uint16_t bits, std::uint32_t* out) {
  auto fail = [&](const std::string& what) {
    return InputError({path.string()}, fmt::format("cannot read {} of page {} of the mask{}", what, page,
                                                   f.message.empty() ? "" : ": " + f.message));
  };
  if (!TIFFIsTiled(f.tif)) {
    std::vector<unsigned char> line(static_cast<std::size_t>(TIFFScanlineSize(f.tif)));
    for (std::uint32_t y = 0; y < h; ++y) {
      if (TIFFReadScanline(f.tif, line.data(), y, 0) < 0) throw fail(fmt::format("row {}", y));
      for (std::uint32_t x = 0; x < w; ++x) out[std::size_t{y} * w + x] = sample_at(line.data(), x, bits);
    }
    return;
  }
  std::uint32_t tw = 0, th = 0;
  TIFFGetField(f.tif, TIFFTAG_TILEWIDTH, &tw);
  TIFFGetField(f.tif, TIFFTAG_TILELENGTH, &th);
  const tmsize_t tile_bytes = TIFFTileSize(f.tif), row_bytes = TIFFTileRowSize(f.tif);
  if (tw == 0 || th == 0 || tile_bytes <= 0 || row_bytes <= 0) throw fail("the tile layout");
  std::vector<unsigned char> tile(static_cast<std::size_t>(tile_bytes));
  for (std::uint32_t y0 = 0; y0 < h; y0 += th)
    for (std::uint32_t x0 = 0; x0 < w; x0 += tw) {
      if (TIFFReadTile(f.tif, tile.data(), x0, y0, 0, 0) < 0) throw fail(fmt::format("the tile at ({}, {})", x0, y0));
      for (std::uint32_t ty = 0; ty < th && y0 + ty < h; ++ty) {
        const unsigned char* row = tile.data() + static_cast<std::size_t>(ty) * static_cast<std::size_t>(row_bytes);
        for (std::uint32_t tx = 0; tx < tw && x0 + tx < w; ++tx)
          out[std::size_t{y0 + ty} * w + x0 + tx] = sample_at(row, tx, bits);
      }
    }
}

}  // namespace

VoxelMask read_mask_tiff(const std::filesystem::path& path, std::uint32_t label) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({path.string()}, "cannot open the mask file (does it exist, and is it a file?)");
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  TiffFile f(path, "r");
  if (!f.tif)
    throw InputError({path.string()}, fmt::format("cannot read the mask as TIFF{}",
                                                  f.message.empty() ? "" : ": " + f.message));
  VoxelMask mask;
  std::vector<std::uint32_t> values;
  std::int64_t page = 0;
  do {
    std::uint32_t w = 0, h = 0;
    std::uint16_t bits = 1, spp = 1, format = SAMPLEFORMAT_UINT;
    TIFFGetField(f.tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(f.tif, TIFFTAG_IMAGELENGTH, &h);
    TIFFGetFieldDefaulted(f.tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(f.tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(f.tif, TIFFTAG_SAMPLEFORMAT, &format);
    if (w == 0 || h == 0) throw InputError({path.string()}, fmt::format("page {} of the mask is empty", page));
    if (spp != 1 || (bits != 1 && bits != 8 && bits != 16 && bits != 32) || format != SAMPLEFORMAT_UINT)
      throw InputError(
          {path.string()},
          fmt::format("page {} of the mask has {} samples of {} bits per pixel: a mask must be one channel "
                      "of 1, 8, 16 or 32 bit unsigned integers",
                      page, spp, bits));
    if (page == 0) {
      mask.size_x = w;
      mask.size_y = h;
    } else if (w != mask.size_x || h != mask.size_y) {
      throw InputError({path.string()}, fmt::format("page {} of the mask is {} x {} pixels but page 0 is {} x {}: every "
                                                    "slice of a stack must have the same size",
                                                    page, w, h, mask.size_x, mask.size_y));
    }
    const auto voxels = static_cast<std::uint64_t>(values.size()) + std::uint64_t{w} * h;
    if (voxels > kMaxMaskVoxels)
      throw InputError({path.string()}, fmt::format("the mask has more than {} voxels by page {} ({} x {} pixels a "
                                                    "page): downsample it (a voxel of 0.1-1 um is plenty for a cell)",
                                                    kMaxMaskVoxels, page, w, h));
    // A page's pixels against the size of the whole file: the compressions masks are written with
    // (PackBits, LZW, Deflate) pack at most about a thousand to one, so a header that claims far more is a
    // broken file, and is refused before gigabytes are allocated for it (found by fuzz_mask).
    if (const double page_bytes = static_cast<double>(w) * h * bits / 8.0;
        page_bytes > kMaxCompressionRatio * static_cast<double>(file_bytes))
      throw InputError({path.string()}, fmt::format("page {} of the mask claims {} x {} pixels of {} bits ({:.3g} MB), "
                                                    "but the whole file is {} bytes: the file is broken",
                                                    page, w, h, bits, page_bytes / 1e6, file_bytes));
    const std::size_t plane = values.size();
    values.resize(static_cast<std::size_t>(voxels));
    read_page(f, path, page, w, h, bits, values.data() + plane);
    ++page;
    if (page > 100000) throw InputError({path.string()}, "the mask has more than 100000 pages");
  } while (TIFFReadDirectory(f.tif));
  // TIFFReadDirectory also returns 0 when the next page cannot be read (a file cut short), with a
  // warning at most: unless the last page read says none follows, that is an error, not the end of the
  // stack, or a truncated mask would pass as a thinner one.
  if (!TIFFLastDirectory(f.tif) || !f.message.empty())
    throw InputError({path.string()}, fmt::format("cannot read page {} of the mask: the file may be cut short{}", page,
                                                  f.message.empty() ? "" : " (" + f.message + ")"));
  mask.size_z = page;
  binarise(path, values, label, mask);
  return mask;
}

VoxelMask read_mask_raw(const std::filesystem::path& path, std::int64_t size_x, std::int64_t size_y,
                        std::int64_t size_z, std::uint32_t label) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({path.string()}, "cannot open the mask file (does it exist, and is it a file?)");
  if (size_x <= 0 || size_y <= 0 || size_z <= 0)
    throw InputError({path.string()}, "a raw mask needs its size (size_x, size_y, size_z) in the scene");
  auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path, ec));
  std::int64_t want = size_x * size_y * size_z;
  if (ec || bytes != want)
    throw InputError({path.string()}, fmt::format("the raw mask file has {} bytes but the scene gives its size as {} x {} "
                                                  "x {} = {} voxels (one byte each)",
                                                  bytes, size_x, size_y, size_z, want));
  std::ifstream in(path, std::ios::binary);
  std::vector<char> raw(static_cast<std::size_t>(want));
  if (!in.read(raw.data(), want)) throw InputError({path.string()}, "cannot read the mask file");
  VoxelMask mask;
  mask.size_x = size_x;
  mask.size_y = size_y;
  mask.size_z = size_z;
  std::vector<std::uint32_t> values(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) values[i] = static_cast<unsigned char>(raw[i]);
  binarise(path, values, label, mask);
  return mask;
}

void write_mask_tiff(const VoxelMask& mask, const std::filesystem::path& path) {
  TUBULE_CHECK_EQ(static_cast<std::int64_t>(mask.inside.size()), mask.count());
  TiffFile f(path, "w");
  if (!f.tif) throw InputError({path.string()}, fmt::format("cannot write the mask{}", f.message.empty() ? "" : ": " + f.message));
  std::vector<unsigned char> line(static_cast<std::size_t>(mask.size_x));
  for (std::int64_t z = 0; z < mask.size_z; ++z) {
    TIFFSetField(f.tif, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(mask.size_x));
    TIFFSetField(f.tif, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(mask.size_y));
    TIFFSetField(f.tif, TIFFTAG_BITSPERSAMPLE, 8);
    TIFFSetField(f.tif, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(f.tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(f.tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(f.tif, TIFFTAG_COMPRESSION, COMPRESSION_PACKBITS);
    TIFFSetField(f.tif, TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(mask.size_y));
    TIFFSetField(f.tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
    TIFFSetField(f.tif, TIFFTAG_PAGENUMBER, static_cast<std::uint16_t>(z), static_cast<std::uint16_t>(mask.size_z));
    for (std::int64_t y = 0; y < mask.size_y; ++y) {
      for (std::int64_t x = 0; x < mask.size_x; ++x) line[static_cast<std::size_t>(x)] = mask.at(x, y, z) ? 255 : 0;
      if (TIFFWriteScanline(f.tif, line.data(), static_cast<std::uint32_t>(y), 0) < 0)
        throw InputError({path.string()}, fmt::format("cannot write the mask{}", f.message.empty() ? "" : ": " + f.message));
    }
    if (!TIFFWriteDirectory(f.tif)) throw InputError({path.string()}, "cannot write the mask");
  }
}

VoxelMask synthetic_cell_mask(std::int64_t size_x, std::int64_t size_y, std::int64_t size_z) {
  VoxelMask m;
  m.size_x = size_x;
  m.size_y = size_y;
  m.size_z = size_z;
  m.inside.assign(static_cast<std::size_t>(m.count()), 0);
  // In grid units: outer ellipsoid filling the grid but for one voxel of margin, slightly flattened on
  // top (a cell spread on a cover slip); nucleus off-centre towards +x.
  DVec3 c(0.5 * size_x, 0.5 * size_y, 0.5 * size_z);
  DVec3 r_cell(0.5 * size_x - 1.0, 0.5 * size_y - 1.0, 0.5 * size_z - 0.5);
  DVec3 c_nuc = c + DVec3(0.18 * size_x, 0.0, 0.0);
  DVec3 r_nuc(0.16 * size_x, 0.2 * size_y, 0.35 * size_z);
  for (std::int64_t z = 0; z < size_z; ++z)
    for (std::int64_t y = 0; y < size_y; ++y)
      for (std::int64_t x = 0; x < size_x; ++x) {
        DVec3 p(x + 0.5, y + 0.5, z + 0.5);
        DVec3 q = (p - c) / r_cell;
        // Flattening: the cell gets thinner towards its rim (a lens rather than an ellipsoid).
        double rim = q.x * q.x + q.y * q.y;
        bool in_cell = rim + q.z * q.z * (1.0 + 1.5 * rim) <= 1.0;
        DVec3 n = (p - c_nuc) / r_nuc;
        bool in_nucleus = glm::dot(n, n) <= 1.0;
        m.inside[static_cast<std::size_t>((z * size_y + y) * size_x + x)] = (in_cell && !in_nucleus) ? 1 : 0;
      }
  return m;
}

}  // namespace tubule
