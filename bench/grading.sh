#!/usr/bin/env bash
# Whole-process benchmark of `robo grade`: 500 submissions of a 10-task sheet (the example sheet and three
# more tasks), the answer files being the six examples under 500 student ids (so 500 personal parameter
# draws). The issue's target: at most 10 s on 2 cores.
#
#   bash bench/grading.sh            # builds the release binary first
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
robo="$PWD/target/release/robo"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed 's/^}$//' examples/grading/solution.robo > "$work/solution.robo"
cat >> "$work/solution.robo" <<'ROBO'
  task rot "Rz(30°)·Rx(20°)" = rotz(30deg) * rotx(20deg)
  task w "the manipulability at q = (30°, 45°)" = manipulability(arm, [30deg, 45deg])
  task n "the number of joints" = arm.n
}
ROBO
mkdir "$work/class"
answers=(examples/grading/answers/*.robo)
for i in $(seq 1 500); do
  cp "${answers[$((i % ${#answers[@]}))]}" "$work/class/s$(printf %04d "$i").robo"
done
tasks=$(grep -c '^  task ' "$work/solution.robo")
echo "sheet: $tasks tasks; class: $(ls "$work/class" | wc -l) answer files; $(nproc) cores"
run() { "$robo" grade "$work/solution.robo" "$work/class" --format csv > "$work/grades.csv"; }
if command -v hyperfine > /dev/null; then
  hyperfine --warmup 1 --runs 5 "$robo grade $work/solution.robo $work/class --format csv"
else
  for k in 1 2 3; do
    start=$(date +%s.%N); run; end=$(date +%s.%N)
    echo "run $k: $(echo "$end - $start" | bc) s"
  done
fi
echo "graded: $(($(wc -l < "$work/grades.csv") - 1)) students"
