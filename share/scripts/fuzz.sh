#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, clang with ASan and UBSan, in
# build-fuzz/) and runs each for SECONDS (default 60), starting from the
# seed corpora in the repository; prints each target's executions and exits
# non-zero when any target found a crash, a sanitizer error, a leak, a hang
# (over 10 s an input) or an allocation over 2 GB. What a target found is
# left in build-fuzz/findings/TARGET/ (the input that did it).
#
#   bash share/scripts/fuzz.sh [SECONDS]
#   bash share/scripts/fuzz.sh --smoke
#
# --smoke (what share/scripts/test.sh runs): each target from a fresh
# corpus, libFuzzer's seed fixed and a fixed number of executions (the
# inputs still vary a little between runs: the scratch file's name holds
# the process id, and error messages quote it). Exploring (SECONDS) uses a
# new random seed each time and keeps the corpus it grew in
# build-fuzz/corpus/.
set -euo pipefail
cd "$(dirname "$0")/../.."
smoke=false
if [ "${1:-}" = --smoke ]; then smoke=true; seconds=600; else seconds=${1:-60}; fi
# Smoke executions per target: about 20 s each on two cores.
declare -A smoke_runs=([TumFile]=300000 [KittiFiles]=60000 [CloudFiles]=100000 [IniConfig]=25000
  [RunFolder]=30000 [ModelFiles]=200000 [RawlogRecords]=7000)
root=$PWD
build=$root/build-fuzz
bash share/scripts/install-deps.sh
CXX=clang++ cmake -S tests/fuzz -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.cmake.log" 2>&1 ||
  { cat "$build.cmake.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1 || { tail -50 "$build.build.log"; exit 1; }

# Each target's seeds: its own corpus, and the files the tests read.
declare -A seeds=(
  [TumFile]="tests/fuzz/corpus/TumFile tests/data/kitti00/ground_truth.txt"
  [KittiFiles]="tests/data/kitti00"
  [CloudFiles]="tests/fuzz/corpus/CloudFiles"
  [IniConfig]="tests/fuzz/corpus/IniConfig config-ini"
  [RunFolder]="tests/fuzz/corpus/RunFolder"
  [ModelFiles]=""
  [RawlogRecords]=""
)
failed=0
printf '%-14s %12s %8s %s\n' target executions seconds result
for target in TumFile KittiFiles CloudFiles IniConfig RunFolder ModelFiles RawlogRecords; do
  work=$build/corpus/$target findings=$build/findings/$target
  limits=(-max_total_time="$seconds")
  if $smoke; then
    work=$build/smoke-corpus/$target
    rm -rf "$work"
    limits=(-seed=1 -runs="${smoke_runs[$target]}" -max_total_time="$seconds")
  fi
  mkdir -p "$work" "$findings"
  # Seeds that are single files go into the working corpus (libFuzzer
  # takes folders).
  dirs=()
  for s in ${seeds[$target]}; do
    if [ -d "$s" ]; then dirs+=("$root/$s"); else cp "$s" "$work/"; fi
  done
  # The whole default configuration is about 20 KB, a run folder's seed 8 KB.
  max_len=8192
  [ "$target" = IniConfig ] && max_len=32768
  [ "$target" = RunFolder ] && max_len=16384
  [ "$target" = RawlogRecords ] && max_len=16384
  log=$build/$target.log
  set +e
  # ModelFiles and RawlogRecords write their own seeds (real payloads and
  # records from the real writers).
  (cd "$findings" && PLACEREC_FUZZ_SEEDS="$work" "$build/fuzz_$target" "${limits[@]}" -max_len=$max_len -timeout=10 \
     -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 "$work" "${dirs[@]}") > "$log" 2>&1
  rc=$?
  set -e
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  took=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  if [ $rc -eq 0 ]; then
    result=clean
  else
    result="FOUND (exit $rc): $(grep -m1 -E '^==[0-9]+==ERROR|^SUMMARY|runtime error|Timeout|out-of-memory' "$log" || echo "see $log")"
    failed=1
  fi
  printf '%-14s %12s %8s %s\n' "$target" "${runs:-?}" "${took:-?}" "$result"
done
exit $failed
