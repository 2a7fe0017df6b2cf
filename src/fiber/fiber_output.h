// Plain outputs of a fiber network, so a user can see it without the renderer: the fibers CSV
// (DESIGN.md: `fiber,index,s_um,x_um,y_um,z_um`, one row per sample along each fiber) and a three-view
// SVG (top x-y, front x-z, side y-z, in third-angle layout) with the compartment's outline.
#pragma once

#include "fiber/network.h"

#include <string>

namespace tubule {

// Samples every step_nm from s = 0, plus the plus end; positions at time t (the motion noise).
std::string fibers_csv(const FiberNetwork& net, double t, double step_nm);
std::string fibers_svg(const FiberNetwork& net, double t, double step_nm);

}  // namespace tubule
