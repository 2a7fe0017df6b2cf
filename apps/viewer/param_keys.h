// Keyframing a scene parameter from the viewer: a `Param` is a constant or a track (anim/track.h);
// the panel's "key" button turns a constant into a one-key track at the current time, and editing an
// animated parameter sets (or inserts) the key at the current time, so what the user sees at t is what
// the scene holds at t. Plain functions on values, tested without a window.
#pragma once

#include "anim/track.h"

namespace tubule::viewer {

inline constexpr double kKeyTimeTolerance_s = 1e-6;

// Sets the value at t: a constant stays constant; a track gets a key at t (replacing one within the
// tolerance, else inserted in time order), keeping its interpolation.
void set_param_at(Param& p, double t, double value);
// Adds a key at t holding the current value at t (a constant becomes a one-key track).
void key_param_at(Param& p, double t);
// Removes the key at t if there is one; a track left without keys becomes the constant it held at t.
void remove_key_at(Param& p, double t);
bool has_key_at(const Param& p, double t);
// Turns a track into the constant it has at t.
void make_constant(Param& p, double t);

}  // namespace tubule::viewer
