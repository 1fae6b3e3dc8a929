#!/usr/bin/env bash
# The README's first command: builds as needed (the default model is
# trained at build time), then runs the main job, placerec-detect, on the
# bundled sample drive and shows its results.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash share/scripts/build.sh
rm -rf build/demo-run
build/bin/placerec-detect --out build/demo-run
echo
echo "== the first loops of build/demo-run/loops.csv"
head -12 build/demo-run/loops.csv
echo
echo "== build/demo-run/report.json"
cat build/demo-run/report.json
echo
echo "The drive from above with its loops: build/demo-run/trajectory.png"
echo "The pose graph in MRPT's viewer: graph-slam --3d --view -i build/demo-run/graph_optimized.graph"
