#include "core/atomic_file.h"

#include "core/error.h"

#include <fstream>
#include <system_error>
#include <unistd.h>

namespace tubule {

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError({path.string()}, fmt::format("cannot write: directory '{}' does not exist", dir.string()));
  }
  fs::path tmp = dir / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({path.string()}, "cannot write: permission denied or read-only location");
    write(out);
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError({path.string()}, "write failed (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError({path.string()}, fmt::format("cannot rename temporary file into place: {}", ec.message()));
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace tubule
