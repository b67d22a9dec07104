#!/usr/bin/env bash
# Whole-process timings of `robo run`, as a user sees them. Uses hyperfine when installed
# (apt-get install hyperfine), else repeats each run and reports the mean of bash's `time`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
robo=target/release/robo
scripts=(bench/small.robo bench/loop_1e6.robo examples/tour.robo bench/ptp_1e6.robo bench/lin_100.robo)
if command -v hyperfine >/dev/null; then
  for s in "${scripts[@]}"; do
    hyperfine --warmup 3 --runs 20 -N "$robo run $s" --export-json /dev/null 2>/dev/null | grep -E "Time|Range" | sed "s|^|$s: |"
  done
else
  for s in "${scripts[@]}"; do
    start=$(date +%s%N)
    for _ in $(seq 20); do "$robo" run "$s" >/dev/null; done
    end=$(date +%s%N)
    echo "$s: mean $(( (end - start) / 20 / 1000 )) µs over 20 runs"
  done
fi
