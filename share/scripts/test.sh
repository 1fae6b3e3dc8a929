#!/usr/bin/env bash
# The README's second command: builds as needed, then runs the whole test
# suite (unit, end-to-end, packaging) and a short run of every fuzz target
# (share/scripts/fuzz.sh --smoke: a fixed sequence of inputs, about 20 s
# each). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash share/scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash share/scripts/fuzz.sh --smoke
