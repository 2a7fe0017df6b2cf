#!/usr/bin/env bash
# GUI test of `tubule view` under a virtual X display it starts itself (xvfb-run -a), driven by real X
# input (xdotool). Usage: gui_test.sh TUBULE_BINARY SOURCE_DIR
#  1. --screenshot: the PNG has the window's size, is not blank, and shows the panels and an image.
#  2. Clicking the microtubules tab and its cap panel, then dragging the sheet bend slider
#     (microtubules.cap.sheet_bend_deg) changes the rendered image, and the scene saved with Ctrl+S
#     afterwards has the new value (and still validates).
#  3. A click on the image picks a molecule (the Selection section describes it) and moves the camera
#     no more than Ctrl+S did before it; its "this protofilament" highlight changes the image and is
#     part of the scene.
#  4. An orbit drag on the image changes it; "bookmark this view" and Ctrl+S save the view as a
#     [[camera.bookmark]]; after another orbit, key 1 brings the bookmarked image back.
#  5. Data: a mistyped trace path is reported and changes nothing; the corrected one puts the trace on
#     microtubule 0 (a [[microtubules.override]]), the image changes, the saved scene has it.
#  6. Reload: editing the file on disk changes the view; an invalid edit shows an error and keeps the
#     previous scene (the image stays as it was; saving writes the last good value).
#  7. A camera that sees only empty space is reported (status blank = true, a hint over the image), and
#     R frames the scene.
# Every wait is bounded; exit 77 (skipped) only when Xvfb or xdotool is not installed.
set -u
BIN=$(realpath "$1")
SRC=$(realpath "$2")

if [ -z "${TUBULE_GUI_TEST_INNER:-}" ]; then
  for tool in xvfb-run Xvfb xdotool convert compare; do
    if ! command -v "$tool" >/dev/null; then
      echo "SKIPPED: $tool is not installed (scripts/install-deps.sh installs it)"
      exit 77
    fi
  done
  export TUBULE_GUI_TEST_INNER=1
  exec timeout -k 5 170 xvfb-run -a -s "-screen 0 1280x720x24" "$0" "$@"
fi

work=$(mktemp -d)
viewer_pid=""
cleanup() {
  if [ -n "$viewer_pid" ] && kill -0 "$viewer_pid" 2>/dev/null; then kill "$viewer_pid"; wait "$viewer_pid" 2>/dev/null; fi
  if [ -n "${KEEP_GUI_TEST:-}" ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  [ -f "$work/status" ] && { echo "--- status"; cat "$work/status"; }
  [ -f "$work/viewer.log" ] && { echo "--- viewer log"; tail -20 "$work/viewer.log"; }
  exit 1
}
# wait_for SECONDS DESCRIPTION COMMAND...: polls every 0.1 s.
wait_for() {
  local limit=$1 what=$2
  shift 2
  local n=$((limit * 10))
  while [ $n -gt 0 ]; do
    if "$@"; then return 0; fi
    if [ -n "$viewer_pid" ] && ! kill -0 "$viewer_pid" 2>/dev/null; then fail "the viewer exited while waiting for: $what"; fi
    sleep 0.1
    n=$((n - 1))
  done
  fail "timed out after ${limit} s waiting for: $what"
}
status_value() { sed -n "s/^$1 = //p" "$work/status" 2>/dev/null; }
status_is() { [ "$(status_value "$1")" = "$2" ]; }
status_at_least() { local v; v=$(status_value "$1"); [ -n "$v" ] && [ "$v" -ge "$2" ]; }
widget() { awk -v k="$1" '$1 == k { print $2, $3, $4, $5 }' "$work/map"; }
has_widget() { [ -n "$(widget "$1")" ]; }
centre() { widget "$1" | awk '{ printf "%d %d", ($1 + $3) / 2, ($2 + $4) / 2 }'; }
# The inner part of the image area (away from the error box at its top and the info line at its bottom).
image_crop() { widget image | awk '{ w = $3 - $1; h = $4 - $2; printf "%dx%d+%d+%d", w - 40, h - 180, $1 + 20, $2 + 150 }'; }
differing_pixels() { compare -metric AE -fuzz 2% "$1" "$2" null: 2>&1 | awk '{ print int($1) }'; }
crop() { convert "$1" -crop "$(image_crop)" +repage "$2"; }
stddev() { convert "$1" -crop "$2" +repage -colorspace Gray -format "%[fx:standard_deviation]" info:; }

cp "$SRC/scenes/default.toml" "$work/scene.toml"
cd "$work" || exit 1

# --- 1. --screenshot -------------------------------------------------------------------------------
timeout 60 "$BIN" view scene.toml --size 960x600 --render-scale 0.4 --screenshot shot.png --after-frames 8 --settle \
  >viewer.log 2>&1 || fail "tubule view --screenshot exited with $?"
[ "$(identify -format %wx%h shot.png)" = "960x600" ] || fail "screenshot is $(identify -format %wx%h shot.png), not 960x600"
colours=$(identify -format %k shot.png)
[ "$colours" -gt 200 ] || fail "screenshot looks blank: $colours colours"
panel_sd=$(stddev shot.png 300x380+10+40)       # the parameter panel: text on a dark background
image_sd=$(stddev shot.png 400x250+450+80)      # the ray-traced image
awk -v a="$panel_sd" -v b="$image_sd" 'BEGIN { exit !(a > 0.03 && b > 0.01) }' ||
  fail "screenshot does not show panels and image (panel sd $panel_sd, image sd $image_sd)"
echo "ok 1: screenshot 960x600, $colours colours, panel sd $panel_sd, image sd $image_sd"

# --- 2. the sheet bend: tabs by click, drag the slider, see the image change, save ------------------
"$BIN" view scene.toml --size 960x600 --render-scale 0.4 --status status --widget-map map --quit-after 140 \
  >viewer.log 2>&1 &
viewer_pid=$!
wait_for 30 "the first converged image" status_is converged true
wid=$(timeout 10 xdotool search --sync --name "tubule view" | head -1)
[ -n "$wid" ] || fail "no window named 'tubule view'"
click() { local x y; read -r x y <<<"$(centre "$1")"; xdotool mousemove --window "$wid" "$x" "$y" click 1; }
# ui_settle: waits until the viewer has drawn three UI frames that began after this call. Before a
# mouseup: ImGui 1.86's GLFW backend reads the pointer once per frame and drops a widget's drag on the
# frame that sees the release, so a last move that lands in the same frame as the release would not
# count (read from the backend's code; the short drags seen under load had another cause, the fields'
# width, see param_panel.cpp). The status file is written every 0.1 s, so first wait for one written
# after this call.
ui_settle() {
  local e n
  e=$(status_value elapsed_s)
  wait_for 10 "a status written after the drag" eval '[ "$(status_value elapsed_s)" != "$e" ]'
  n=$(status_value ui_frames)
  wait_for 10 "three more UI frames" status_at_least ui_frames $((n + 3))
}
# drag X0 Y0 X1 Y1 XDOTOOL-COMMANDS...: presses at (X0, Y0) of the window, runs the moves (one xdotool
# process, so in order), which end at (X1, Y1), and lets go there once the pointer is there and the
# viewer has drawn frames with it (ui_settle).
pointer_at() {  # X Y, in the window's coordinates
  local wx wy px py
  read -r wx wy <<<"$(xdotool getwindowgeometry --shell "$wid" | sed -n 's/^[XY]=//p' | tr '\n' ' ')"
  read -r px py <<<"$(xdotool getmouselocation --shell | sed -n 's/^[XY]=//p' | tr '\n' ' ')"
  [ "$px" = $((wx + $1)) ] && [ "$py" = $((wy + $2)) ]
}
drag() {
  local x0=$1 y0=$2 x1=$3 y1=$4
  shift 4
  xdotool mousemove --window "$wid" "$x0" "$y0" mousedown 1 "$@"
  wait_for 10 "the pointer at ($x1, $y1), the end of the drag" pointer_at "$x1" "$y1"
  ui_settle
  xdotool mouseup 1
}
# snap NAME: the window once the image has converged for the newest request.
snap() { wait_for 30 "a converged image ($1)" status_is converged true; import -window "$wid" "$1.png"; crop "$1.png" "$1_img.png"; }
# open_tab TAB WIDGET: clicks the tab until WIDGET is drawn (a tab bar's first frame may place its
# tabs before their widths are known, so a click there can miss).
open_tab() {
  local n
  wait_for 10 "$1 in the widget map" has_widget "$1"
  for n in 1 2 3 4 5; do
    click "$1"
    for _ in $(seq 20); do has_widget "$2" && return 0; sleep 0.1; done
  done
  fail "clicking $1 did not show $2"
}
open_tab tab:microtubules tab:microtubules/cap
open_tab tab:microtubules/cap microtubules.cap.cap_length_nm
slider=microtubules.cap.sheet_bend_deg
# Scroll the panel with the wheel until the slider is on screen (the map lists visible widgets).
for _ in $(seq 30); do
  has_widget "$slider#frame" && break
  xdotool mousemove --window "$wid" 180 300 click 5
  sleep 0.15
done
wait_for 5 "the sheet bend slider on screen" has_widget "$slider#frame"
has_widget microtubules.cap.gtp_cap_length_nm && fail "the cap panel shows hydrolysis keys: they have their own panel"
snap a
gen=$(status_value scene_generation)
# A slider sets the value under the mouse: press at 55% of its frame, drag to 85% (about +69 deg: ImGui
# maps the frame less its padding and grab).
read -r x0 y0 x1 y1 <<<"$(widget "$slider#frame")"
y=$(((y0 + y1) / 2))
xa=$((x0 + (x1 - x0) * 55 / 100))
xb=$((x0 + (x1 - x0) * 85 / 100))
moves=()
for x in $(seq "$xa" 8 "$xb") "$xb"; do moves+=(mousemove --window "$wid" "$x" "$y" sleep 0.03); done
drag "$xa" "$y" "$xb" "$y" "${moves[@]}"
xdotool mousemove --window "$wid" 700 200  # off the slider: its tooltip would cover part of the image
wait_for 10 "the edit to reach the scene" status_at_least scene_generation $((gen + 1))
snap b
changed=$(differing_pixels a_img.png b_img.png)
[ "$changed" -gt 2000 ] || fail "dragging the sheet bend changed only $changed pixels of the image"
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved" status_at_least saves 1
bend=$(sed -n 's/^sheet_bend_deg = \([0-9.e+-]*\).*/\1/p' scene.toml)
awk -v e="$bend" 'BEGIN { exit !(e > 62 && e < 76) }' || fail "saved sheet_bend_deg is '$bend', expected where the drag let go (about 69)"
"$BIN" validate scene.toml >/dev/null || fail "the saved scene does not validate"
echo "ok 2: dragging the sheet bend changed $changed image pixels; saved sheet_bend_deg = $bend"

# --- 3. pick a molecule, highlight its protofilament -----------------------------------------------
# xdotool lets Ctrl go before S: the S of Ctrl+S must not have flown the camera back a step.
status_is camera scene || fail "Ctrl+S moved the camera (camera = $(status_value camera))"
# The view looks down onto the microtubule's end: try points below the centre (the tube) until one hits.
read -r ix0 iy0 ix1 iy1 <<<"$(widget image)"
cx=$(((ix0 + ix1) / 2)) cy=$(((iy0 + iy1) / 2))
picked=""
for dy in 0 40 80 -40 120 20; do
  picks=$(status_value picks)
  xdotool mousemove --window "$wid" "$cx" $((cy + dy)) click 1
  wait_for 10 "a pick result" status_at_least picks $((picks + 1))
  if status_at_least selected 0; then picked=$dy; break; fi
done
[ -n "$picked" ] || fail "no click on the image picked a molecule (selected = $(status_value selected))"
selection=$(status_value selection)
status_is camera scene || fail "a click to pick moved the camera (camera = $(status_value camera))"
case "$selection" in *"microtubule 0, protofilament"*"phase"*) ;; *) fail "the selection says: $selection" ;; esac
click panel:View
wait_for 10 "the Selection section's highlight buttons" has_widget view:highlight:this_protofilament
has_widget view:selection || fail "the View tab does not show the selection"
gen=$(status_value scene_generation)
click view:highlight:this_protofilament
wait_for 10 "the highlight to reach the scene" status_at_least scene_generation $((gen + 1))
highlight=$(status_value highlight)
case "$highlight" in "mt 0 protofilament "*) ;; *) fail "render.highlight is '$highlight'" ;; esac
snap c
changed=$(differing_pixels b_img.png c_img.png)
[ "$changed" -gt 300 ] || fail "highlighting a protofilament changed only $changed pixels"
echo "ok 3: picked at dy = $picked: ${selection//|/; }; highlight '$highlight' changed $changed pixels"

# --- 4. orbit, bookmark, come back -----------------------------------------------------------------
# orbit DX: a left drag across the image, from its centre.
orbit() {
  local req
  req=$(status_value request)
  local moves=() dx
  for dx in 10 20 40 60 80 "$1"; do moves+=(mousemove --window "$wid" $((cx + dx)) $((cy + dx / 4)) sleep 0.03); done
  drag "$cx" "$cy" $((cx + $1)) $((cy + $1 / 4)) "${moves[@]}"
  wait_for 10 "the new view to reach the renderer" status_at_least request $((req + 1))
}
orbit 100
status_is camera free || fail "an orbit drag did not switch to the free camera (camera = $(status_value camera))"
snap d
changed=$(differing_pixels c_img.png d_img.png)
[ "$changed" -gt 2000 ] || fail "an orbit drag changed only $changed pixels"
click view:bookmark
wait_for 10 "the bookmark to reach the scene" status_at_least bookmarks 1
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved with its bookmark" status_at_least saves 2
grep -q '^\[\[camera.bookmark\]\]' scene.toml || fail "the saved scene has no [[camera.bookmark]]"
grep -q '^name = "view 1"' scene.toml || fail "the saved bookmark is not named 'view 1'"
orbit 160
snap e
[ "$(differing_pixels d_img.png e_img.png)" -gt 2000 ] || fail "the second orbit drag did not change the image"
req=$(status_value request)
xdotool mousemove --window "$wid" "$cx" "$cy" key 1
wait_for 10 "key 1 to move the camera" status_at_least request $((req + 1))
snap f
back=$(differing_pixels d_img.png f_img.png)
# The saved view is rounded to a picometre, so a few occlusion and lens samples may land differently.
[ "$back" -lt 1500 ] || fail "key 1 did not bring back the bookmarked view ($back pixels differ from it)"
echo "ok 4: orbit changed $changed pixels; bookmark saved; key 1 came back to it ($back pixels differ)"

# --- 5. Data: a length trace onto microtubule 0 ---------------------------------------------------
cp "$SRC/scenes/data/catastrophe-rescue-trace.csv" trace.csv
open_tab panel:Data data:one
click data:one
wait_for 10 "microtubule 0 to be chosen" status_is data_mt 0
click data:trace_path
xdotool type --delay 30 "trace.csvx"
wait_for 10 "the typed trace path" status_is trace_path trace.csvx
gen=$(status_value scene_generation)
click data:load
wait_for 10 "the missing trace to be reported" eval 'case "$(status_value data_error)" in *trace.csvx*) true ;; *) false ;; esac'
[ "$(status_value scene_generation)" = "$gen" ] || fail "a trace that cannot be read changed the scene"
click data:trace_path
xdotool keydown BackSpace
sleep 0.1  # held for a few UI frames (ImGui 1.86 misses a press and release between two frames)
xdotool keyup BackSpace
wait_for 10 "the corrected trace path" status_is trace_path trace.csv
click data:load
wait_for 10 "the trace to reach the scene" status_at_least scene_generation $((gen + 1))
status_is overrides 1 || fail "loading a trace onto microtubule 0 made $(status_value overrides) overrides, not 1"
snap i
changed=$(differing_pixels f_img.png i_img.png)
[ "$changed" -gt 2000 ] || fail "the trace on microtubule 0 changed only $changed pixels"
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved with the override" status_at_least saves 3
grep -q '^\[\[microtubules.override\]\]' scene.toml || fail "the saved scene has no [[microtubules.override]]"
grep -q '^trace_csv = "trace.csv"' scene.toml || fail "the saved override does not name trace.csv"
out=$("$BIN" validate scene.toml 2>&1) || fail "the scene saved with the override does not validate: $out"
echo "ok 5: $(status_value data_message); the missing trace.csvx was reported and changed nothing; $changed pixels changed"

# --- 6. reload from disk ----------------------------------------------------------------------------
reloads=$(status_value reloads)
sed -i 's/^exposure = [^ ]*/exposure = 0.4/' scene.toml
wait_for 10 "the edit on disk to be reloaded" status_at_least reloads $((reloads + 1))
snap g
changed=$(differing_pixels i_img.png g_img.png)
[ "$changed" -gt 2000 ] || fail "reloading exposure = 0.4 changed only $changed pixels"
[ "$(status_value bookmarks)" = 1 ] || fail "the reloaded scene lost its bookmark"
sed -i 's/^exposure = [^ ]*/exposure = -3/' scene.toml
wait_for 10 "the invalid edit to be reported" status_at_least reload_failures 1
err=$(status_value reload_error)
case "$err" in *render.exposure*) ;; *) fail "reload error does not name render.exposure: $err" ;; esac
snap h
kept=$(differing_pixels g_img.png h_img.png)
[ "$kept" -lt 200 ] || fail "after an invalid edit the image changed ($kept pixels): the last good scene was not kept"
# The error is shown over the image: its top strip changed.
top=$(widget image | awk '{ printf "%dx%d+%d+%d", $3 - $1 - 20, 60, $1 + 10, $2 + 2 }')
convert g.png -crop "$top" +repage g_top.png
convert h.png -crop "$top" +repage h_top.png
shown=$(differing_pixels g_top.png h_top.png)
[ "$shown" -gt 300 ] || fail "the reload error is not shown over the image ($shown pixels differ)"
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved again" status_at_least saves 4
grep -q '^exposure = 0.4 ' scene.toml || fail "saving after the invalid edit did not write the last good scene: $(grep '^exposure' scene.toml)"
echo "ok 6: reload changed $changed pixels; invalid edit kept the image ($kept pixels differ), error shown ($shown)"

xdotool key ctrl+q
for _ in $(seq 50); do kill -0 "$viewer_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$viewer_pid" 2>/dev/null; then fail "Ctrl+Q did not close the viewer"; fi
wait "$viewer_pid" || fail "the viewer exited with $?"
viewer_pid=""

# --- 7. a view of empty space says so, and R frames the scene ------------------------------------
cp "$SRC/scenes/sphere-pillar.toml" away.toml  # the Fig. 2c assembly, framed by default; here looked away from
cat >>away.toml <<'TOML'
[[camera.key]]
position_y_nm = 5000.0
target_y_nm = 10000.0
TOML
rm -f status map  # the last viewer's
"$BIN" view away.toml --size 960x600 --render-scale 0.4 --status status --widget-map map --quit-after 60 \
  >viewer.log 2>&1 &
viewer_pid=$!
wait_for 30 "the first converged image of the camera looking away" status_is converged true
status_is blank true || fail "a view of empty space is not reported as blank"
wid=$(timeout 10 xdotool search --sync --name "tubule view" | head -1)
[ -n "$wid" ] || fail "no window named 'tubule view'"
read -r ix iy <<<"$(centre image)"
xdotool mousemove --window "$wid" "$ix" "$iy" key r
wait_for 20 "R to frame the scene (an image that is not blank)" status_is blank false
echo "ok 7: the view of empty space was reported, and R framed the scene"
xdotool key ctrl+q
for _ in $(seq 50); do kill -0 "$viewer_pid" 2>/dev/null || break; sleep 0.1; done
wait "$viewer_pid" || fail "the viewer exited with $?"
viewer_pid=""
echo "PASS"
