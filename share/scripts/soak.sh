#!/usr/bin/env bash
# A long drive through placerec-detect, its memory and rate measured.
#
#   bash share/scripts/soak.sh [FRAMES] [WORK_DIR]
#
# Simulates an urban drive of FRAMES frames (default 10,000: urban seed 61,
# 20 km at 4 m/s, 2 frames a second, a VLP-16 at 0.4 degrees and 320x240
# JPEG stereo pairs, so that the drive is long rather than heavy; about
# 700 MB), runs placerec-detect on it with the default model and
# configuration, and samples the process every 2 s: resident memory
# (VmRSS) and the frames done (its progress lines, every tenth of the
# drive). Writes WORK_DIR/soak.csv (seconds, rss_kb, frames) and prints
# the peak memory, the memory and rate at each progress line, and the
# rate of the first and last spans. WORK_DIR defaults to build/soak. Needs
# the build (share/scripts/build.sh). The progress of a gz rawlog runs
# ahead of the frames (share/doc/hardening.md, "The soak"): past its 100%
# line the frames come only with the final line.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
frames=${1:-10000}
work=${2:-$root/build/soak}
bin=$root/build/bin
mkdir -p "$work"
drive=$work/drive
if [ ! -f "$drive/drive.rawlog" ] || [ "$(cat "$drive/frames" 2>/dev/null)" != "$frames" ]; then
  rm -rf "$drive"
  echo "soak: simulating $frames frames into $drive"
  "$bin/placerec-rawlog" simulate --profile urban --seed 61 --length 20000 --rate 2 --speed 4 --lidar vlp16 \
    --azimuth-resolution 0.4 --image-size 320x240 --image-format jpg --max-frames "$frames" --out "$drive" \
    > "$work/simulate.log" 2>&1
  echo "$frames" > "$drive/frames"
fi
out=$work/run
rm -rf "$out"
"$bin/placerec-detect" --rawlog "$drive/drive.rawlog" --out "$out" > "$work/detect.out" 2> "$work/detect.err" &
pid=$!
start=$(date +%s.%N)
echo "seconds,rss_kb,frames" > "$work/soak.csv"
while kill -0 "$pid" 2> /dev/null; do
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2> /dev/null || true)
  done_frames=$(grep -o '[0-9]* frames,' "$work/detect.err" 2> /dev/null | tail -1 | grep -o '[0-9]*' || true)
  now=$(date +%s.%N)
  [ -n "$rss" ] && echo "$(echo "$now - $start" | bc),$rss,${done_frames:-0}" >> "$work/soak.csv"
  sleep 2
done
wait "$pid" || { echo "soak: placerec-detect failed (exit $?), see $work/detect.err" >&2; exit 1; }
tail -4 "$work/detect.out"
# The memory and rate at each progress line: the first sample that saw it.
awk -F, -v total="$frames" '
  NR == 1 { next }
  { if ($2 > peak) peak = $2 }
  $3 > last_frames {
    if (last_frames > 0 || $3 > 0) {
      rate = ($3 - last_frames) / ($1 - last_t)
      printf "  %6d frames at %7.1f s: %7.1f MB resident, %5.2f frames/s over the span before\n", $3, $1, $2 / 1024, rate
      if (first_rate == "" && $3 > 0) first_rate = rate
      final_rate = rate
    }
    last_frames = $3; last_t = $1
  }
  END {
    printf "  peak resident memory %.1f MB; first span %.2f frames/s, last span %.2f (%+.0f%%)\n",
      peak / 1024, first_rate, final_rate, 100 * (final_rate - first_rate) / first_rate
  }' "$work/soak.csv"
