// The TOML writer: a schema visitor that writes every key in schema order, each with a short comment
// giving its meaning, unit and range, so a written scene is complete, lossless and readable.
#include "core/atomic_file.h"
#include "scene/describe.h"
#include "scene/scene_io.h"
#include "scene/toml_text.h"

#include <cmath>

namespace tubule {
namespace {

std::string comment(const FieldInfo& info) {
  std::string c = std::string(info.doc);
  if (!info.unit.empty()) c += fmt::format(" [{}]", info.unit);
  return c;
}

class Writer {
 public:
  explicit Writer(std::string header) : header_(std::move(header)) {}

  void field(const FieldInfo& info, double value) { line(info, toml_number(value)); }
  void field(const FieldInfo& info, std::int64_t value) { line(info, fmt::format("{}", value)); }
  void field(const FieldInfo& info, bool value) { line(info, value ? "true" : "false"); }
  void field(const FieldInfo& info, const std::string& value) { line(info, toml_string(value)); }
  void field(const FieldInfo& info, const Param& value) { line(info, toml_param(value)); }

  template <class E, std::size_t N>
  void choice(const FieldInfo& info, E value, std::span<const EnumName<E>, N> names) {
    for (const auto& e : names)
      if (e.value == value) line(info, toml_string(e.name));
  }

  template <class T>
  void table(const FieldInfo& info, T& sub) {
    Writer child(join(info.key));
    child.doc_ = std::string(info.doc);
    describe(child, sub);
    children_ += child.render(false);
  }

  template <class T>
  void optional_table(const FieldInfo& info, std::optional<T>& sub) {
    if (sub) table(info, *sub);
  }

  template <class T>
  void table_array(const FieldInfo& info, std::vector<T>& items) {
    for (T& item : items) {
      Writer child(join(info.key));
      child.doc_ = std::string(info.doc);
      if constexpr (requires { item.index(); }) {
        std::visit(
            [&](auto& alt) {
              child.line({"kind", "", "which kind of item this is"}, toml_string(std::decay_t<decltype(alt)>::kind));
              describe(child, alt);
            },
            item);
      } else {
        describe(child, item);
      }
      children_ += child.render(true);
    }
  }

  template <class... Ts>
  void variant_table(const FieldInfo& info, std::variant<Ts...>& value) {
    Writer child(join(info.key));
    child.doc_ = std::string(info.doc);
    std::visit(
        [&](auto& alt) {
          child.line({"kind", "", "which kind of table this is"}, toml_string(std::decay_t<decltype(alt)>::kind));
          describe(child, alt);
        },
        value);
    children_ += child.render(false);
  }

  std::string render(bool array_item) const {
    std::string out;
    if (!header_.empty()) {
      out += "\n";
      if (!doc_.empty() && !array_item) out += fmt::format("# {}\n", doc_);
      out += array_item ? fmt::format("[[{}]]\n", header_) : fmt::format("[{}]\n", header_);
    }
    return out + lines_ + children_;
  }

 private:
  void line(const FieldInfo& info, const std::string& value) {
    lines_ += fmt::format("{} = {}  # {}\n", info.key, value, comment(info));
  }
  std::string join(std::string_view key) const {
    return header_.empty() ? std::string(key) : fmt::format("{}.{}", header_, key);
  }

  std::string header_;
  std::string doc_;
  std::string lines_;
  std::string children_;
};

}  // namespace

std::string write_scene_string(const Scene& scene) {
  Scene copy = scene;  // describe() takes mutable references; the writer only reads
  Writer root("");
  describe(root, copy);
  return "# tubule scene (written by tubule; every key is listed, see docs/scene-format.md)\n" + root.render(false);
}

void write_scene_file(const Scene& scene, const std::filesystem::path& path) {
  write_file_atomically(path, write_scene_string(scene));
}

}  // namespace tubule
