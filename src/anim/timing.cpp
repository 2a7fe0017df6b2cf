#include "anim/timing.h"

namespace tubule {

std::string_view easing_name(Easing e) {
  switch (e) {
    case Easing::Linear: return "linear";
    case Easing::Smooth: return "smooth";
    case Easing::EaseIn: return "ease_in";
    case Easing::EaseOut: return "ease_out";
  }
  return "linear";
}

}  // namespace tubule
