#!/usr/bin/env bash
# A fuzzing campaign: `fuzz/run.sh [SECONDS]` (default 3600) splits the time over the three targets
# (parse, run, structured), seeds their corpora from examples/, tests/cases/ and stdlib/, and reports what it
# found. Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`). Crashes land in
# fuzz/artifacts/<target>/; each becomes a regression case in tests/cases/.
set -uo pipefail
cd "$(dirname "$0")"
total=${1:-3600}
each=$((total / 3))
for t in parse run structured; do
  mkdir -p "corpus/$t"
  if [ "$t" != structured ]; then
    find ../examples ../tests/cases ../stdlib -name '*.robo' -exec cp {} "corpus/$t/" \; 2>/dev/null || true
  fi
done
for t in parse run structured; do
  echo "== $t for ${each}s"
  cargo +nightly fuzz run "$t" -- -max_total_time="$each" -timeout=1 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 2>&1 | tail -n 25 || echo "== $t stopped early: see fuzz/artifacts/$t/"
done
ls artifacts/*/ 2>/dev/null && echo "crashes above" || echo "no crashes"
