#!/usr/bin/env bash
# Trains the default model placerec-detect loads, the way the shipped one in
# share/model/ was trained: both streams' vocabularies and FAB-MAP models,
# from two simulated drives of seeds no test drives (urban seed 2, rural
# seed 3), with the default configuration's [vocabulary_training] and
# [fabmap_training].
#
#   bash share/scripts/train-default-model.sh [--bin DIR] OUT_DIR
#   bash share/scripts/train-default-model.sh --ship
#
# OUT_DIR receives the model (model.ini and four files) and, in
# OUT_DIR/drives/, the two training drives. --bin: the folder of
# placerec-rawlog and placerec-train (default build/bin). --ship trains
# into a scratch folder and replaces share/model/'s files with the result
# and their SHA256SUMS, which the build checks. The manifest records the
# nearest-centre kernel this CPU ran (k-means rounds by it; the retraining
# test compares bytes only on a CPU that runs the same one). About 5
# minutes on two cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$root/build/bin
ship=false
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift 2 ;;
    --ship) ship=true; shift ;;
    -*) echo "train-default-model.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
if $ship; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
else
  [ $# -eq 1 ] || { echo "usage: train-default-model.sh [--bin DIR] OUT_DIR | --ship" >&2; exit 2; }
  out=$1
fi
mkdir -p "$out/drives"
drive_options=(--rate 0.9 --speed 10 --azimuth-resolution 0.5 --image-format jpg)
"$bin/placerec-rawlog" simulate --profile urban --seed 2 --length 1360 "${drive_options[@]}" \
  --out "$out/drives/urban2" > "$out/drives/urban2.log"
"$bin/placerec-rawlog" simulate --profile rural --seed 3 --length 2400 "${drive_options[@]}" \
  --out "$out/drives/rural3" > "$out/drives/rural3.log"
"$bin/placerec-train" model --rawlog "$out/drives/urban2/drive.rawlog" \
  --rawlog "$out/drives/rural3/drive.rawlog" --config "$root/config-ini/placerec.ini" --out "$out" --quiet

if $ship; then
  files=(model.ini lidar.voc lidar.fabmap video.voc video.fabmap)
  dest=$root/share/model
  mkdir -p "$dest"
  for f in "${files[@]}"; do cp "$out/$f" "$dest/$f"; done
  (cd "$dest" && sha256sum "${files[@]}" > SHA256SUMS)
  echo "share/model/: trained again ($(grep nearest_centre_kernel "$dest/model.ini")); commit it with SHA256SUMS"
fi
