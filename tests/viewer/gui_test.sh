#!/usr/bin/env bash
# GUI test of `tubule view` under a virtual X display it starts itself (xvfb-run -a), driven by real X
# input (xdotool). Usage: gui_test.sh TUBULE_BINARY SOURCE_DIR
#  1. --screenshot: the PNG has the window's size, is not blank, and shows the panels and an image.
#  2. Dragging the render.exposure field with the mouse changes the rendered image, and the scene
#     saved with Ctrl+S afterwards has the new value (and still validates).
#  3. Reload: editing the file on disk changes the view; an invalid edit shows an error and keeps the
#     previous scene (the image stays as it was; saving writes the last good value).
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

# --- 2. drag a parameter, see the image change, save -----------------------------------------------
"$BIN" view scene.toml --size 960x600 --render-scale 0.4 --status status --widget-map map --quit-after 140 \
  >viewer.log 2>&1 &
viewer_pid=$!
wait_for 30 "the first converged image" status_is converged true
wid=$(timeout 10 xdotool search --sync --name "tubule view" | head -1)
[ -n "$wid" ] || fail "no window named 'tubule view'"
wait_for 10 "the render tab in the widget map" has_widget tab:render
read -r x y <<<"$(centre tab:render)"
xdotool mousemove --window "$wid" "$x" "$y" click 1
wait_for 10 "the render tab's first field" has_widget render.width
# Scroll the panel with the wheel until render.exposure is on screen (the map lists visible widgets).
for _ in $(seq 30); do
  has_widget render.exposure && break
  xdotool mousemove --window "$wid" 180 300 click 5
  sleep 0.15
done
wait_for 5 "the render.exposure field on screen" has_widget render.exposure
sleep 0.3
wait_for 30 "a converged image" status_is converged true
import -window "$wid" a.png
gen=$(status_value scene_generation)
read -r x y <<<"$(centre render.exposure)"
xdotool mousemove --window "$wid" "$x" "$y" mousedown 1
sleep 0.2
for dx in 10 30 60 90 120 150; do
  xdotool mousemove --window "$wid" $((x + dx)) "$y"
  sleep 0.05
done
sleep 0.2
xdotool mouseup 1
wait_for 10 "the edit to reach the scene" status_at_least scene_generation $((gen + 1))
wait_for 30 "the edited image to converge" status_is converged true
import -window "$wid" b.png
crop a.png a_img.png
crop b.png b_img.png
changed=$(differing_pixels a_img.png b_img.png)
[ "$changed" -gt 2000 ] || fail "dragging render.exposure changed only $changed pixels of the image"
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved" status_at_least saves 1
exposure=$(sed -n 's/^exposure = \([0-9.e+-]*\).*/\1/p' scene.toml)
awk -v e="$exposure" 'BEGIN { exit !(e > 1.2) }' || fail "saved render.exposure is '$exposure', expected the dragged value (> 1.2)"
"$BIN" validate scene.toml >/dev/null || fail "the saved scene does not validate"
echo "ok 2: drag changed $changed image pixels; saved exposure = $exposure"

# --- 3. reload from disk ----------------------------------------------------------------------------
reloads=$(status_value reloads)
sed -i 's/^exposure = [^ ]*/exposure = 0.4/' scene.toml
wait_for 10 "the edit on disk to be reloaded" status_at_least reloads $((reloads + 1))
wait_for 30 "the reloaded image to converge" status_is converged true
import -window "$wid" c.png
crop c.png c_img.png
changed=$(differing_pixels b_img.png c_img.png)
[ "$changed" -gt 2000 ] || fail "reloading exposure = 0.4 changed only $changed pixels"
sed -i 's/^exposure = [^ ]*/exposure = -3/' scene.toml
wait_for 10 "the invalid edit to be reported" status_at_least reload_failures 1
err=$(status_value reload_error)
case "$err" in *render.exposure*) ;; *) fail "reload error does not name render.exposure: $err" ;; esac
sleep 0.5
wait_for 30 "a converged image" status_is converged true
import -window "$wid" d.png
crop d.png d_img.png
kept=$(differing_pixels c_img.png d_img.png)
[ "$kept" -lt 200 ] || fail "after an invalid edit the image changed ($kept pixels): the last good scene was not kept"
# The error is shown over the image: its top strip changed.
top=$(widget image | awk '{ printf "%dx%d+%d+%d", $3 - $1 - 20, 60, $1 + 10, $2 + 2 }')
convert c.png -crop "$top" +repage c_top.png
convert d.png -crop "$top" +repage d_top.png
shown=$(differing_pixels c_top.png d_top.png)
[ "$shown" -gt 300 ] || fail "the reload error is not shown over the image ($shown pixels differ)"
xdotool mousemove --window "$wid" 700 200 key ctrl+s
wait_for 10 "the scene to be saved again" status_at_least saves 2
grep -q '^exposure = 0.4 ' scene.toml || fail "saving after the invalid edit did not write the last good scene: $(grep '^exposure' scene.toml)"
echo "ok 3: reload changed $changed pixels; invalid edit kept the image ($kept pixels differ), error shown ($shown)"

xdotool key ctrl+q
for _ in $(seq 50); do kill -0 "$viewer_pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$viewer_pid" 2>/dev/null; then fail "Ctrl+Q did not close the viewer"; fi
wait "$viewer_pid" || fail "the viewer exited with $?"
viewer_pid=""
echo "PASS"
