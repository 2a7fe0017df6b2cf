#!/bin/sh
# CTest: the Simularium viewer's own code (npm @aics/simularium-viewer, its file reader under Node) loads
# tubule's --format simularium export of scenes/cytosim-aster.toml with the right number of frames, agents
# per frame (one fiber per microtubule, one sphere per cap or free dimer, counted independently in the
# CSV export of the same frames), types and plots. The package is installed into
# tests/clients/simularium/node_modules (ignored by git) from its package-lock.json on the first run.
# Exit 77 (skipped) when node or npm is missing or the package cannot be installed. Every wait is bounded.
# Usage: simularium_viewer.sh TUBULE_BINARY SOURCE_DIR
set -eu
tubule=$1
here=$2/tests/clients/simularium
command -v node >/dev/null 2>&1 || { echo "node not installed: skipped"; exit 77; }
if [ ! -d "$here/node_modules/@aics/simularium-viewer" ]; then
  command -v npm >/dev/null 2>&1 || { echo "npm not installed: skipped"; exit 77; }
  (cd "$here" && timeout 240 npm ci --no-audit --no-fund --ignore-scripts >/dev/null 2>&1) ||
    { echo "npm ci of @aics/simularium-viewer failed (no registry?): skipped"; exit 77; }
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$2/scenes/cytosim-aster.toml
# Frames 0, 10, ..., 60: the three report frames and the interpolation between them.
"$tubule" -q export "$scene" --format simularium --frames 0:60 --frame-step 10 -o "$work/a.simularium"
fibers="" spheres="" agents=""
for f in 0 10 20 30 40 50 60; do
  "$tubule" -q export "$scene" --format csv --frame $f -o "$work/f.csv"
  # Microtubules with a lattice (an assembled or cap dimer), and the distinct dimers in a cap or free.
  nf=$(awk -F, 'NR > 1 && $12 != "free" { print $1 }' "$work/f.csv" | sort -u | wc -l)
  ns=$(awk -F, 'NR > 1 && $12 != "assembled" { print $1 "," $2 "," $3 }' "$work/f.csv" | sort -u | wc -l)
  fibers="$fibers${fibers:+,}$nf" spheres="$spheres${spheres:+,}$ns" agents="$agents${agents:+,}$((nf + ns))"
done
got=$(cd "$here" && timeout 120 node --import ./register.mjs read_simularium.mjs "$work/a.simularium" 2>&1 | grep '^TUBULE' || true)
echo "viewer: $got"
want="TUBULE frames=7 totalSteps=7 agents=$agents fibers=$fibers spheres=$spheres unknown_types=0 bad_fibers=0 units=µm,s camera=yes types=microtubule#growing,microtubule#shrinking,microtubule#paused,tubulin#GTP,tubulin#GDP plots=3xscatter/lines@time;1xhistogram;2xscatter/lines@time"
echo "wanted: $want"
[ "$got" = "$want" ] || { echo "FAIL: the viewer read other frames, agents, types or plots"; exit 1; }
# Too large a file is refused, naming a subsampling that fits, and nothing is written.
if "$tubule" -q export "$scene" --format simularium --max-mb 0.1 -o "$work/big.simularium" 2>"$work/err"; then
  echo "FAIL: --max-mb 0.1 wrote a file"; exit 1
fi
grep -q -- "--frame-step [0-9]" "$work/err" && grep -q -- "--tubulin-every [0-9]" "$work/err" ||
  { echo "FAIL: the refusal names no subsampling:"; cat "$work/err"; exit 1; }
[ ! -e "$work/big.simularium" ] || { echo "FAIL: a refused export left a file"; exit 1; }
echo "ok"
