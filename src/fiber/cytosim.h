// Cytosim in: the fibers of a Cytosim simulation (Nedelec & Foethke 2007, New J. Phys. 9:427), read from
// its text reports, as the fibers of a scene ([fibers] source = "cytosim"): each becomes a microtubule
// whose centreline follows the fiber's vertices over time and whose length follows the fiber's.
//
// `report fiber:points` (Cytosim's src/sim/simul_report.cc, reportFiberPoints), in the layouts recent and
// older versions print:
//   % frame N                       a frame starts (a frame also ends at the next `% frame`)
//   % time T                        optional: its time (else N x the frame interval)
//   % report fiber:point            ignored, as any other comment line
//   % identity posX posY posZ curvature   (or `% id ...`): the columns; posZ absent in 2D
//   % fiber f1:0001 0.1000          a fiber: CLASS:ID, then the segmentation (or an older f0:1:228)
//   1 +0.3693 +0.3680 +0.1678 0.0000      a vertex: identity x y [z] [curvature], minus end first
//   % end   or   % end report       the frame ends
// `report fiber:end` (reportFiberEnds), optional: per frame rows `class identity length stateP posP dirP
// [stateM posM dirM]` (header `% class identity length stateP ...`), the plus-end state 0 white (static),
// 1 green (growing), 2 yellow, 3 orange, 4 red (shrinking); matched to the fibers by identity and frame.
//
// Every malformed line is an InputError at file:line (nothing is guessed); numbers must be finite,
// coordinates within 1e6 report units, frame numbers within 1e9 in size and times within 1e9 s; frame
// times must increase. The reader is one pass over the lines.
//
// The fibers over time (build_cytosim_network): the vertices of each report frame, times the units
// factor, are the fiber's shape at that frame's time (a natural cubic spline through them, which passes
// through every vertex); between frames the shape is interpolated smoothly (Catmull-Rom in time, node by
// node of the arc-length table, fiber.h FiberShapeKeys), and beyond its own length at a frame a shape
// goes on straight along its end tangent (the longest length is the lattice's). The length is the
// spline's length at each frame, linear in between; phase from the plus-end state where given (1
// growing, 4 shrinking, 0 paused), else from the sign of the change. A fiber that appears after the
// first frame grows from nothing over the frame interval before it; one that vanishes shrinks to nothing
// over the interval after its last frame (born and die). Identity: the Cytosim fiber ID.
#pragma once

#include "fiber/network.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace tubule {

// One fiber in one report frame.
struct CytosimFiberState {
  std::size_t frame = 0;         // index into CytosimReport::frames
  std::vector<DVec3> points;     // report units, minus end first
  std::vector<int> point_lines;  // the line of each vertex
  int line = 0;                  // of its `% fiber` line
  int plus_end_state = -1;       // from report fiber:end; -1 = not given
};

struct CytosimFiberTrack {
  std::string class_name;  // "f1"
  std::int64_t id = 0;     // Cytosim identity
  std::vector<CytosimFiberState> states;  // by frame, increasing
};

struct CytosimFrame {
  std::int64_t number = 0;
  double time = 0.0;
  bool has_time = false;
  int line = 0;
};

struct CytosimReport {
  std::string file;
  std::vector<CytosimFrame> frames;
  std::vector<CytosimFiberTrack> fibers;  // in order of first appearance
};

// `report fiber:points` text; `file` names it in errors.
CytosimReport parse_cytosim_points(std::string_view text, const std::string& file);
CytosimReport read_cytosim_points(const std::filesystem::path& path);
// Adds the plus-end states of a `report fiber:end` text to `report` (frames matched by number).
void parse_cytosim_ends(std::string_view text, const std::string& file, CytosimReport& report);
void read_cytosim_ends(const std::filesystem::path& path, CytosimReport& report);

// The classes to take: "" = all, else names separated by spaces or commas ("f1 f2"). Throws InputError
// (no position) naming the classes the report has when a name matches none.
std::vector<CytosimFiberTrack> select_cytosim_classes(const CytosimReport& report, std::string_view classes);

struct CytosimSettings {
  double unit_nm = 1000.0;          // nm per report length unit (Cytosim: um)
  double time_scale = 1.0;          // scene seconds per report second
  double frame_interval_s = 1.0;    // report seconds between frames without `% time`
  std::string classes;              // see select_cytosim_classes
};

// The report time of frame k (its `% time`, else number x frame_interval_s), in scene seconds.
double cytosim_frame_time(const CytosimReport& report, std::size_t k, const CytosimSettings& s);

// Longest fiber build_cytosim_network takes: a millimetre, beyond any cell (a longer one is most likely a
// wrong cytosim_unit_nm); it bounds a shape's arc-length table to 50,000 nodes.
inline constexpr double kMaxCytosimFiberNm = 1e6;
// Largest coordinate of a vertex, in nm (report units x cytosim_unit_nm): a metre, as a scene's places
// (scene/describe.h kMaxPlaceNm).
inline constexpr double kMaxCytosimPlaceNm = 1e9;

// The fibers over time and their lengths (FiberNetwork::lengths), fiber.id = its index; unbounded
// compartment. Throws InputError for a report that gives no usable fiber, a vertex beyond
// kMaxCytosimPlaceNm (at the vertex's line) or a fiber longer than kMaxCytosimFiberNm (at its line).
FiberNetwork build_cytosim_network(const CytosimReport& report, const CytosimSettings& settings);
// What build_cytosim_network will hold: every shape's table (48 bytes a node every 20 nm of the fiber's
// longest length), for the scene's memory check.
double cytosim_network_bytes(const CytosimReport& report, const CytosimSettings& settings);

}  // namespace tubule
