#!/usr/bin/env bash
# `make demo`: renders tubule's built-in default scene (scenes/default.toml, embedded in the binary)
# to out/demo.mp4 (H.264 through ffmpeg) and a poster frame out/demo.png, and says where they are.
# Usage: scripts/demo.sh BUILD_DIR. DEMO_SIZE (default 960x540) and DEMO_SPP (default 4) trade quality
# for time; the defaults finish in well under 5 minutes on 2 cores (docs/performance.md).
set -euo pipefail
build=${1:-build}
size=${DEMO_SIZE:-960x540}
spp=${DEMO_SPP:-4}
tubule="$build/bin/tubule"
[ -x "$tubule" ] || { echo "demo: $tubule not found: build first (make build)" >&2; exit 1; }
mkdir -p out
start=$(date +%s)
# Frames are re-rendered every time (--overwrite) so the movie always shows the current build.
"$tubule" render -o out/demo-frames --size "$size" --spp "$spp" --overwrite --video out/demo.mp4
# The poster: one frame of the growing phase (alpha pink, GTP-beta yellow, GDP-beta blue), higher quality.
frames=$(ls out/demo-frames/frame_*.png | wc -l)
poster=$(( frames * 2 / 5 ))
"$tubule" -q render -o out/demo-poster --frames "$poster:$poster" --size 1280x720 --spp 16 --overwrite
cp "out/demo-poster/$(printf 'frame_%05d.png' "$poster")" out/demo.png
echo "demo: $(( $(date +%s) - start )) s; movie: $(pwd)/out/demo.mp4 ($frames frames, $size), poster: $(pwd)/out/demo.png"
