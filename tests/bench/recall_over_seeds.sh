#!/usr/bin/env bash
# Recall and precision of placerec-detect over many simulated worlds: for
# each seed, simulates the profile's drive (the acceptance drives' options),
# runs the detector and the evaluator, and prints the evaluator's table and
# recall breakdown. Seeds must be ones no test or training uses.
#
#   bash tests/bench/recall_over_seeds.sh OUT_DIR urban 101,102,103,104,105 [--config FILE.ini]
#   bash tests/bench/recall_over_seeds.sh OUT_DIR rural 201,202,203,204,205
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n 2,9p "$0"
  exit 2
fi
out=$1; profile=$2; seeds=$3; shift 3
bin="$(cd "$(dirname "$0")/../.." && pwd)/build/bin"
case "$profile" in
  urban) length=1360 ;;
  rural) length=2400 ;;
  *) echo "recall_over_seeds: profile must be urban or rural, not '$profile'" >&2; exit 2 ;;
esac
mkdir -p "$out"
for seed in ${seeds//,/ }; do
  drive="$out/$profile$seed"
  if [ ! -f "$drive/drive.rawlog" ]; then
    "$bin/placerec-rawlog" simulate --profile "$profile" --seed "$seed" --length "$length" \
      --rate 0.9 --speed 10 --azimuth-resolution 0.5 --image-format jpg --out "$drive" > /dev/null
  fi
  "$bin/placerec-detect" --rawlog "$drive/drive.rawlog" --out "$drive/run" --quiet "$@" > /dev/null
  "$bin/placerec-eval" --run "$drive/run" "$@" > /dev/null
  echo "## $profile seed $seed"
  echo
  cat "$drive/run/table.md"
  echo
done
