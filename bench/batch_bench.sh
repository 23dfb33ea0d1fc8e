#!/usr/bin/env bash
# Batch benchmarks (issue 14, docs/studies.md), whole processes on this machine, each against its baseline in
# the same run (load on the machine from other work lowers the speed-up; `uptime` is printed):
#   1. the safety suite as batch cells: sessions (flights) per hour per core, --jobs 1, against the same
#      flights in one process (`pavtrainer safety --jobs 1`);
#   2. the same cells with --jobs 1 and --jobs 2: the speed-up (target >= 1.8x; needs 2 idle cores);
#   3. one `batch --index` cell against `fly` of the same command line (the cell's --print-command), each
#      REPS times, alternating: the cell's overhead (target <= 5 %).
#   bash bench/batch_bench.sh [build/trainer/pavtrainer] [COUNT] [REPS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
EXE="$(cd "$ROOT" && realpath "${1:-build/trainer/pavtrainer}")"
COUNT="${2:-24}"
REPS="${3:-5}"
WORK="$(mktemp -d /tmp/pav-batch-bench.XXXXXX)"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
echo "load: $(uptime | sed 's/.*load average/load average/')"
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }

conds=3  # --mode both: off, paper, improved
t0=$(now); "$EXE" batch --suite safety --count "$COUNT" --out s1 --jobs 1 >/dev/null; t1=$(now)
"$EXE" batch --suite safety --count "$COUNT" --out s2 --jobs 2 >/dev/null; t2=$(now)
w1=$(secs "$t0" "$t1"); w2=$(secs "$t1" "$t2")
t3=$(now); "$EXE" safety --count "$COUNT" --jobs 1 >/dev/null; t4=$(now)
w0=$(secs "$t3" "$t4")
n=$((COUNT * conds))
awk -v n="$n" -v w="$w1" 'BEGIN { printf "safety suite, --jobs 1: %d flights in %.2f s = %.0f sessions per hour per core\n", n, w, n / w * 3600 }'
awk -v n="$n" -v w="$w0" -v w1="$w1" 'BEGIN { printf "  baseline: pavtrainer safety --jobs 1 (one process): %.2f s = %.0f sessions per hour per core; cells cost %.2fx\n", w, n / w * 3600, w1 / w }'
awk -v a="$w1" -v b="$w2" 'BEGIN { printf "safety suite, --jobs 2: %.2f s; speed-up 1 -> 2 processes %.2fx (target >= 1.8x)\n", b, a / b }'
cmp -s <("$EXE" analyze s1) <("$EXE" analyze s2) && echo "           (--jobs 1 and --jobs 2 tables identical)"

# One cell of the tiny study vs the same fly command line, alternating so that drift hits both alike.
STUDY="$ROOT/assets/studies/assist-haptics.json"
"$EXE" batch "$STUDY" --out cell --index 1 --print-command > cmd.txt
"$EXE" batch "$STUDY" --out cell --index 0 >/dev/null  # the folder and its index exist
args="$(sed 's/^.* pavtrainer //' cmd.txt)"
tb=0; tf=0; lb=""; lf=""
for r in $(seq 1 "$REPS"); do
  rm -rf cell/sessions fly && mkdir -p fly/sessions  # the results folder and its index stay, as in a study
  a=$(now); "$EXE" batch "$STUDY" --out cell --index 1 >/dev/null; b=$(now)
  cp -r cell/pilots fly/
  c=$(now); (cd fly && eval "\"$EXE\" $args" >/dev/null); d=$(now)
  tb=$(awk -v s="$tb" -v x="$(secs "$a" "$b")" 'BEGIN { print s + x }')
  tf=$(awk -v s="$tf" -v x="$(secs "$c" "$d")" 'BEGIN { print s + x }')
  lb="$lb $(secs "$a" "$b")"; lf="$lf $(secs "$c" "$d")"
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
mb=$(echo "$lb" | median); mf=$(echo "$lf" | median)
awk -v b="$tb" -v f="$tf" -v r="$REPS" 'BEGIN { printf "one --index cell %.3f s vs fly %.3f s (mean of %d): overhead %+.1f %% (target <= 5 %%)\n", b / r, f / r, r, (b / f - 1) * 100 }'
awk -v b="$mb" -v f="$mf" -v r="$REPS" 'BEGIN { printf "one --index cell %.3f s vs fly %.3f s (median of %d): overhead %+.1f %%\n", b, f, r, (b / f - 1) * 100 }'
