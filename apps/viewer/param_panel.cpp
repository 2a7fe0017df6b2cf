// The schema visitor drawing ImGui widgets. Each describe() call lands in one of the overloads below.
#include "viewer/param_panel.h"

#include "scene/describe.h"
#include "viewer/param_keys.h"

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <variant>

namespace tubule::viewer {

void record_item(WidgetMap* map, const std::string& key) {
  if (!map || !ImGui::IsItemVisible()) return;  // scrolled out or clipped: not clickable
  ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  (*map)[key] = {a.x, a.y, b.x, b.y};
}

namespace {

template <class T>
struct is_variant : std::false_type {};
template <class... Ts>
struct is_variant<std::variant<Ts...>> : std::true_type {};

bool finite_range(const FieldInfo& info) { return std::isfinite(info.min) && std::isfinite(info.max); }
bool short_range(const FieldInfo& info) { return finite_range(info) && info.max - info.min <= 360.0; }

std::string range_text(const FieldInfo& info) {
  auto b = [](double x) { return std::isinf(x) ? std::string(x > 0 ? "inf" : "-inf") : fmt::format("{}", x); };
  return fmt::format("[{}, {}]", b(info.min), b(info.max));
}

class PanelVisitor {
 public:
  PanelVisitor(double t, WidgetMap* map, bool tabs, std::string_view select) : t_(t), map_(map), tabs_(tabs), select_(select) {}
  bool changed = false;

  void field(const FieldInfo& info, double& v) {
    double x = v;
    if (number(info, x)) {
      v = x;
      changed = true;
    }
    after(info);
  }

  void field(const FieldInfo& info, std::int64_t& v) {
    label_width();
    std::int64_t x = v;
    bool edited;
    std::string label = widget_label(info);
    if (short_range(info)) {
      auto lo = static_cast<std::int64_t>(info.min), hi = static_cast<std::int64_t>(info.max);
      edited = ImGui::SliderScalar(label.c_str(), ImGuiDataType_S64, &x, &lo, &hi, nullptr, ImGuiSliderFlags_AlwaysClamp);
    } else {
      float speed = static_cast<float>(std::max(0.2, std::abs(static_cast<double>(x)) * 0.005));
      edited = ImGui::DragScalar(label.c_str(), ImGuiDataType_S64, &x, speed);
    }
    if (edited) {
      x = static_cast<std::int64_t>(std::clamp(static_cast<double>(x), info.min, info.max));
      if (x != v) v = x, changed = true;
    }
    after(info);
  }

  void field(const FieldInfo& info, bool& v) {
    if (ImGui::Checkbox(widget_label(info).c_str(), &v)) changed = true;
    after(info);
  }

  void field(const FieldInfo& info, std::string& v) {
    label_width();
    if (ImGui::InputText(widget_label(info).c_str(), &v)) changed = true;
    after(info);
  }

  void field(const FieldInfo& info, Param& p) {
    double x = p.at(t_);
    bool keyed = has_key_at(p, t_);
    if (p.animated()) {
      // Animated: tint the widget (amber on a key at t, teal between keys).
      ImGui::PushStyleColor(ImGuiCol_FrameBg, keyed ? ImVec4(0.45f, 0.33f, 0.05f, 0.9f) : ImVec4(0.08f, 0.30f, 0.32f, 0.9f));
    }
    bool edited = number(info, x);
    if (p.animated()) ImGui::PopStyleColor();
    if (edited) {
      set_param_at(p, t_, x);
      changed = true;
    }
    after(info);
    std::string key = path(info.key);
    ImGui::SameLine();
    if (ImGui::SmallButton(fmt::format("K##{}", info.key).c_str())) {
      key_param_at(p, t_);
      changed = true;
    }
    record_item(map_, key + "#key");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("add a key at t = %.3f s (the parameter becomes a keyframed track)", t_);
    if (p.animated()) {
      ImGui::SameLine();
      ImGui::BeginDisabled(!keyed);
      if (ImGui::SmallButton(fmt::format("-K##{}", info.key).c_str())) {
        remove_key_at(p, t_);
        changed = true;
      }
      ImGui::EndDisabled();
      ImGui::SameLine();
      if (ImGui::SmallButton(fmt::format("X##{}", info.key).c_str())) {
        make_constant(p, t_);
        changed = true;
      }
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%zu keys; X makes it the constant it has now", p.track.keys().size());
    }
  }

  template <class E, std::size_t N>
  void choice(const FieldInfo& info, E& v, std::span<const EnumName<E>, N> names) {
    label_width();
    std::string current;
    for (const auto& e : names)
      if (e.value == v) current = std::string(e.name);
    if (ImGui::BeginCombo(widget_label(info).c_str(), current.c_str())) {
      for (const auto& e : names) {
        bool sel = e.value == v;
        if (ImGui::Selectable(std::string(e.name).c_str(), sel) && !sel) {
          v = e.value;
          changed = true;
        }
      }
      ImGui::EndCombo();
    }
    after(info);
  }

  template <class T>
  void table(const FieldInfo& info, T& sub) {
    if (depth_ == 0 && !tabs_) {
      ImGui::SetNextItemOpen(true);
      bool open = ImGui::CollapsingHeader(std::string(info.key).c_str());
      record_item(map_, fmt::format("tab:{}", info.key));
      if (open) nested(info.key, [&] { describe(*this, sub); });
      return;
    }
    if (depth_ == 0) {
      bool open = ImGui::BeginTabItem(std::string(info.key).c_str(), nullptr,
                                      info.key == select_ ? ImGuiTabItemFlags_SetSelected : 0);
      record_item(map_, fmt::format("tab:{}", info.key));
      if (ImGui::IsItemHovered() && !info.doc.empty()) ImGui::SetTooltip("%s", std::string(info.doc).c_str());
      if (!open) return;
      ImGui::BeginChild("params", ImVec2(0, 0), false);
      nested(info.key, [&] { describe(*this, sub); });
      ImGui::EndChild();
      ImGui::EndTabItem();
      return;
    }
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    bool open = ImGui::TreeNode(std::string(info.key).c_str());
    record_item(map_, path(info.key));
    if (ImGui::IsItemHovered() && !info.doc.empty()) ImGui::SetTooltip("%s", std::string(info.doc).c_str());
    if (!open) return;
    nested(info.key, [&] { describe(*this, sub); });
    ImGui::TreePop();
  }

  template <class T>
  void optional_table(const FieldInfo& info, std::optional<T>& sub) {
    if (sub) table(info, *sub);
    // Absent tables are not shown: adding one needs values no default can guess (edit the file).
  }

  template <class T>
  void table_array(const FieldInfo& info, std::vector<T>& items) {
    ImGui::SetNextItemOpen(items.size() <= 4 || !tabs_, tabs_ ? ImGuiCond_Once : ImGuiCond_Always);
    bool open = ImGui::TreeNode(fmt::format("{} ({})##{}", info.key, items.size(), info.key).c_str());
    record_item(map_, path(info.key));
    if (ImGui::IsItemHovered() && !info.doc.empty()) ImGui::SetTooltip("%s", std::string(info.doc).c_str());
    if (!open) return;
    std::optional<std::size_t> remove;
    for (std::size_t k = 0; k < items.size(); ++k) {
      ImGui::PushID(static_cast<int>(k));
      std::string name = fmt::format("{}[{}]", info.key, k);
      T& item = items[k];
      if constexpr (is_variant<T>::value) {
        std::visit([&](auto& alt) { name += fmt::format(" {}", std::decay_t<decltype(alt)>::kind); }, item);
      }
      ImGui::SetNextItemOpen(items.size() <= 4 || !tabs_, tabs_ ? ImGuiCond_Once : ImGuiCond_Always);
      bool item_open = ImGui::TreeNode(name.c_str());
      ImGui::SameLine();
      if (ImGui::SmallButton("remove")) remove = k;
      if (item_open) {
        nested(fmt::format("{}[{}]", info.key, k), [&] {
          if constexpr (is_variant<T>::value) {
            std::visit([&](auto& alt) { describe(*this, alt); }, item);
          } else {
            describe(*this, item);
          }
        });
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
    if constexpr (!is_variant<T>::value) {
      if (ImGui::SmallButton("add")) {
        items.push_back(items.empty() ? T{} : items.back());
        changed = true;
      }
    } else {
      if (!items.empty() && ImGui::SmallButton("duplicate last")) {
        items.push_back(items.back());
        changed = true;
      }
    }
    if (remove) {
      items.erase(items.begin() + static_cast<std::ptrdiff_t>(*remove));
      changed = true;
    }
    ImGui::TreePop();
  }

  // One table whose `kind` picks the alternative: its fields are editable, the kind is not (edit the file).
  template <class... Ts>
  void variant_table(const FieldInfo& info, std::variant<Ts...>& value) {
    std::string name(info.key);
    std::visit([&](auto& alt) { name += fmt::format(" ({})", std::decay_t<decltype(alt)>::kind); }, value);
    ImGui::SetNextItemOpen(true, ImGuiCond_Once);
    bool open = ImGui::TreeNode(fmt::format("{}##{}", name, info.key).c_str());
    record_item(map_, path(info.key));
    if (ImGui::IsItemHovered() && !info.doc.empty()) ImGui::SetTooltip("%s", std::string(info.doc).c_str());
    if (!open) return;
    nested(info.key, [&] { std::visit([&](auto& alt) { describe(*this, alt); }, value); });
    ImGui::TreePop();
  }

 private:
  template <class F>
  void nested(std::string_view key, F&& body) {
    std::string saved = prefix_;
    prefix_ = path(key);
    ++depth_;
    ImGui::PushID(std::string(key).c_str());
    body();
    ImGui::PopID();
    --depth_;
    prefix_ = saved;
  }

  std::string path(std::string_view key) const { return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key); }
  std::string widget_label(const FieldInfo& info) const { return std::string(info.key); }
  void label_width() const { ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x * 0.45f)); }

  // A double in its range, with its unit in the display format.
  bool number(const FieldInfo& info, double& x) {
    label_width();
    std::string fmtstr = info.unit.empty() ? "%.4g" : fmt::format("%.4g {}", info.unit);
    std::string label = widget_label(info);
    bool edited;
    if (short_range(info)) {
      edited = ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &x, &info.min, &info.max, fmtstr.c_str(),
                                   ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_NoRoundToFormat);
    } else {
      double span = finite_range(info) ? info.max - info.min : kInf;
      float speed = static_cast<float>(std::min(span * 0.002, std::max(std::abs(x), 1.0) * 0.01));
      edited = ImGui::DragScalar(label.c_str(), ImGuiDataType_Double, &x, speed, nullptr, nullptr, fmtstr.c_str(),
                                 ImGuiSliderFlags_NoRoundToFormat);
    }
    if (!std::isfinite(x)) return false;
    x = std::clamp(x, info.min, info.max);
    return edited;
  }

  void after(const FieldInfo& info) {
    record_item(map_, path(info.key));
    if (ImGui::IsItemHovered()) {
      std::string tip = std::string(info.doc);
      if (!info.unit.empty()) tip += fmt::format("\nunit: {}", info.unit);
      if (std::isfinite(info.min) || std::isfinite(info.max)) tip += fmt::format("\nrange: {}", range_text(info));
      tip += fmt::format("\nkey: {}", path(info.key));
      ImGui::SetTooltip("%s", tip.c_str());
    }
  }

  double t_;
  WidgetMap* map_;
  bool tabs_;
  std::string_view select_;
  int depth_ = 0;
  std::string prefix_;
};

}  // namespace

bool scene_panels(Scene& scene, double t, WidgetMap* map, bool tabs, std::string_view select_tab) {
  PanelVisitor v(t, map, tabs, select_tab);
  if (!tabs) {
    describe(v, scene);
  } else if (ImGui::BeginTabBar("tables", ImGuiTabBarFlags_FittingPolicyScroll)) {
    describe(v, scene);
    ImGui::EndTabBar();
  }
  return v.changed;
}

namespace {
// Lists the dotted keys the panel visitor records, without drawing anything.
class KeyLister {
 public:
  std::vector<std::string> keys;
  template <class T>
  void field(const FieldInfo& info, T&) { keys.push_back(path(info.key)); }
  template <class E, std::size_t N>
  void choice(const FieldInfo& info, E&, std::span<const EnumName<E>, N>) { keys.push_back(path(info.key)); }
  template <class T>
  void table(const FieldInfo& info, T& sub) { nested(info.key, [&] { describe(*this, sub); }); }
  template <class T>
  void optional_table(const FieldInfo& info, std::optional<T>& sub) {
    if (sub) table(info, *sub);
  }
  template <class T>
  void table_array(const FieldInfo& info, std::vector<T>& items) {
    for (std::size_t k = 0; k < items.size(); ++k)
      nested(fmt::format("{}[{}]", info.key, k), [&] {
        if constexpr (is_variant<T>::value) std::visit([&](auto& alt) { describe(*this, alt); }, items[k]);
        else describe(*this, items[k]);
      });
  }
  template <class... Ts>
  void variant_table(const FieldInfo& info, std::variant<Ts...>& value) {
    nested(info.key, [&] { std::visit([&](auto& alt) { describe(*this, alt); }, value); });
  }

 private:
  template <class F>
  void nested(std::string_view key, F&& body) {
    std::string saved = prefix_;
    prefix_ = path(key);
    body();
    prefix_ = saved;
  }
  std::string path(std::string_view key) const { return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key); }
  std::string prefix_;
};
}  // namespace

std::vector<std::string> schema_field_keys(Scene& scene) {
  KeyLister l;
  describe(l, scene);
  return l.keys;
}

}  // namespace tubule::viewer
