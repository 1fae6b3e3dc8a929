#!/usr/bin/env bash
# The README's first command: builds as needed, then runs the main job,
# placerec-detect, on the bundled sample drive and shows its results.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash share/scripts/build.sh
rm -rf build/demo-run
build/bin/placerec-detect --out build/demo-run
echo
echo "== build/demo-run/run.json"
cat build/demo-run/run.json
