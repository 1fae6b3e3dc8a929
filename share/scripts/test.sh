#!/usr/bin/env bash
# The README's second command: builds as needed, then runs the whole test
# suite (unit, end-to-end, packaging) and a short run of every fuzz target
# (share/scripts/fuzz.sh --smoke: a fixed sequence of inputs, about 20 s
# each). Exits non-zero on any failure.
#
# --sanitize: builds the project with AddressSanitizer, LeakSanitizer and
# UndefinedBehaviorSanitizer in build-sanitize/ (apart from build/) and runs
# the suite there; any report fails its test. [-R REGEX] limits the tests.
# The stock MRPT tools (rawlog-edit) cannot load an instrumented plugin
# into their uninstrumented process, so the test that runs one is
# left out there.
set -euo pipefail
cd "$(dirname "$0")/../.."
if [[ "${1:-}" == "--sanitize" ]]; then
	shift
	bash share/scripts/install-deps.sh
	cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLACEREC_SANITIZE=ON \
		-DPLACEREC_BUILD_BENCHMARKS=OFF
	# The build trains the default model with the instrumented tools: the
	# sanitizers watch that too.
	export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
	export LSAN_OPTIONS="suppressions=$PWD/share/scripts/lsan.supp:print_suppressions=0"
	export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
	cmake --build build-sanitize -j"$(nproc)"
	ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -E "StockMrptTools" "$@"
	exit 0
fi
bash share/scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
bash share/scripts/fuzz.sh --smoke
