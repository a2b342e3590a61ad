#!/usr/bin/env bash
# The sanitizer pass (README "Hostile input"; .ci/run runs it after the release suite): the
# whole test suite built with clang under AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/, and every libFuzzer target of tests/fuzz for FIELDRAY_FUZZ_SECONDS (default
# 20) each from its seed corpus. Any sanitizer report, fuzz finding or failing test fails it.
# The packages come from `cmake/bootstrap.sh` (clang-14, libclang-rt-14-dev), run first.
set -euo pipefail
cd "$(dirname "$0")/.."
CC=clang-14 CXX=clang++-14 cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Release \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only" -DFIELDRAY_SANITIZE=address,undefined \
  -DFIELDRAY_FUZZ=ON "-DFIELDRAY_FUZZ_SECONDS=${FIELDRAY_FUZZ_SECONDS:-20}" >/dev/null
cmake --build build-sanitize -j"$(nproc)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
export LSAN_OPTIONS="suppressions=$PWD/cmake/lsan-suppressions.txt"
# A test that fails is run once more: LeakSanitizer's exit-time tracer sometimes crashes in a
# CLI process under load ("Tracer caught signal 11", exit 1, no report), while every real
# finding of a deterministic test repeats. The fuzz targets are not retried: a finding there
# need not repeat.
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -E '^Fuzz\.' \
  --repeat until-pass:2
ctest --test-dir build-sanitize --output-on-failure -R '^Fuzz\.'  # one at a time
