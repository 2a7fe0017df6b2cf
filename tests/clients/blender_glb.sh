#!/bin/sh
# CTest: Blender (Debian's, headless) imports tubule's glTF exports with the expected number of objects
# and animation keyframes, and the scene's camera (keyed per frame in the animated form). Exit 77 (skipped) when Blender is not installed. Every wait is bounded.
# Usage: blender_glb.sh TUBULE_BINARY SOURCE_DIR
set -eu
tubule=$1
here=$2/tests/clients
command -v blender >/dev/null 2>&1 || { echo "blender not installed: skipped"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# 3 base pairs = 18 instances of 6 templates (A-T, G-C, A-T: phosphate, sugar, A, T, G, C); 9 frames.
cat > "$work/dna.toml" <<'TOML'
[scene]
fps = 4
duration_s = 2.0
[dna]
base_pairs = 3
sequence = "AGA"
[dna.unwind]
start_s = 0.25
end_s = 1.75
travel_s = 1.0
TOML
"$tubule" -q export "$work/dna.toml" --format glb --animated --frames 0:8 --lod blob -o "$work/animated.glb"
"$tubule" -q export "$work/dna.toml" --format glb --frame 4 --lod atoms -o "$work/instanced.glb"

run_blender() {
  # No display is needed in background mode; HOME keeps Blender's config out of the user's.
  HOME="$work" PATH=/usr/bin:/bin:$PATH timeout 150 blender -b --factory-startup --python-exit-code 1 \
    --python "$here/blender_import_glb.py" -- "$1" 2>&1 | grep '^TUBULE' || true
}

fail=0
a=$(run_blender "$work/animated.glb")
echo "animated: $a"
case "$a" in
  "TUBULE objects=18 keyframes=[9] cameras=1 camera_keys=9 "*" visible=18") ;;
  *) echo "FAIL: expected 18 objects with 9 keyframes each, and the scene's camera keyed at each"; fail=1 ;;
esac
i=$(run_blender "$work/instanced.glb")
echo "instanced: $i"
# Blender 3.4 does not know EXT_mesh_gpu_instancing and shows each of the 6 meshes once; from
# Blender 3.6 on, the importer makes one object per instance (18).
case "$i" in
  "TUBULE objects=6 "*|"TUBULE objects=18 "*) ;;
  *) echo "FAIL: expected 6 (meshes) or 18 (instances) objects"; fail=1 ;;
esac

# A microtubule grows, then shrinks: its instance count changes every frame. Every dimer seen in frames 0..6 is a
# node; Blender must show, at each keyframe, exactly the instances of that frame (counted in the CSV
# export of the same frame).
cat > "$work/grow.toml" <<'TOML'
[scene]
fps = 4
duration_s = 2.0
[microtubules]
count = 1
layout = "line"
fiber_length_um = 0.2
[microtubules.dynamics]
source = "keyframes"
length_um = { keys = [[0.0, 0.03], [0.75, 0.1], [1.5, 0.04]], interp = "linear" }
[microtubules.cap]
cap_length_nm = 20.0
free_cloud_length_nm = 20.0
TOML
"$tubule" -q export "$work/grow.toml" --format glb --animated --frames 0:6 --lod blob -o "$work/grow.glb"
expected=""
for f in 0 1 2 3 4 5 6; do
  n=$("$tubule" -q export "$work/grow.toml" --format csv --frame $f | tail -n +2 | wc -l)
  expected="$expected${expected:+,}$n"
done
g=$(run_blender "$work/grow.glb")
echo "growing and shrinking: $g"
echo "expected visible per frame: $expected"
case "$g" in
  *" keyframes=[7] "*" visible=$expected") ;;
  *) echo "FAIL: expected 7 keyframes per curve and visible instances $expected"; fail=1 ;;
esac
exit $fail
