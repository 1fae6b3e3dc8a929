#!/usr/bin/env bash
# Installs missing Debian packages, configures (Release) and builds the
# project into build/ (executables in build/bin). Safe to run repeatedly.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash share/scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
