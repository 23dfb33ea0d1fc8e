#!/usr/bin/env bash
# Structure changes must not change results. Records every shipped scenario (and the pilot scripts on the
# head-on case) with one pavtrainer binary into a folder:
#   bash scripts/golden.sh record OLD_PAVTRAINER DIR
# then replays each recorded session with another binary and names the first differing field of any that
# diverges (exit 1 if one does):
#   bash scripts/golden.sh check NEW_PAVTRAINER DIR
# or records them all again with the other binary into DIR.new and lists, field by field, every value of the
# frames, events and summary that differs (scripts/compare_sessions.py), and compares the text outputs (analyze,
# progress, report, safety tables) byte for byte; exit 1 unless every file is the same bytes:
#   bash scripts/golden.sh diff NEW_PAVTRAINER DIR
set -uo pipefail
export SOURCE_DATE_EPOCH=1765000000  # created_utc: the same bytes from every run
mode=${1:?record|check|diff}; bin=${2:?pavtrainer binary}; dir=${3:?folder}
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sc="$root/assets/scenarios"; pilots="$root/assets/pilots"
case "$mode" in
record)
  mkdir -p "$dir"
  fly() { local name=$1; shift; "$bin" fly --record "$dir/$name.json" "$@" >/dev/null || echo "FAILED $name"; }
  fly headon --scenario "$sc/paper-headon.json"
  fly headon-no-assist --scenario "$sc/paper-headon.json" --no-assist
  fly headon-depth --scenario "$sc/paper-headon.json" --sensor depth --duration 10
  fly headon-stereo --scenario "$sc/paper-headon-stereo.json"
  fly pedestrian-stereo --scenario "$sc/pedestrian-headon-stereo.json"
  for p in "$pilots"/*.json; do
    n=$(basename "$p" .json)
    case "$n" in airway-autopilot | operators-route) continue ;; esac # (they fly a route: the head-on case has none)
    fly "headon-$n" --scenario "$sc/paper-headon.json" --pilot "script:$p" --participant 1 --duration 20
  done
  for e in forward-backward left-right up-down; do
    "$bin" experiment --scenario "$sc/experiment-$e.json" --record "$dir/experiment-$e.json" >/dev/null ||
      echo "FAILED experiment-$e"
  done
  # Every other shipped scenario (its own pilot and duration), every lesson, the filter mode on the head-on case.
  for s in "$sc"/*.json; do
    n=$(basename "$s" .json)
    case "$n" in paper-headon | paper-headon-stereo | pedestrian-headon-stereo | experiment-*) continue ;; esac
    fly "scenario-$n" --scenario "$s"
  done
  fly headon-filter --scenario "$sc/paper-headon.json" --set assist.mode=filter
  for l in "$root"/assets/lessons/*.json; do
    n=$(basename "$l" .json)
    "$bin" fly --lesson "$l" --participant trainee --record "$dir/lesson-$n.json" >/dev/null 2>&1
    [ -f "$dir/lesson-$n.json" ] || echo "FAILED lesson-$n"
  done
  # What the analysis commands print and write of them (the text outputs: compared as bytes).
  mkdir -p "$dir/out"
  "$bin" analyze "$dir/headon.json" >"$dir/out/analyze-headon.txt" 2>&1
  "$bin" progress "$dir" --csv "$dir/out/progress.csv" >"$dir/out/progress.txt" 2>&1
  # A study and a small safety suite, sessions and tables.
  "$bin" batch "$root/assets/studies/tiny.json" --out "$dir/study" --jobs 2 >/dev/null 2>&1 || echo "FAILED study"
  "$bin" analyze "$dir/study" >"$dir/out/analyze-study.txt" 2>&1
  "$bin" analyze "$dir/study" --csv "$dir/out/analyze-study.csv" >/dev/null 2>&1
  mkdir -p "$dir/safety"
  "$bin" safety --count 26 --seed 3 --jobs 2 --record "$dir/safety" --csv "$dir/out/safety.csv" \
    --json "$dir/out/safety.json" >"$dir/out/safety.txt" 2>&1
  "$bin" report "$dir/headon.json" --out "$dir/report-headon" >/dev/null 2>&1 &&
    cp "$dir/report-headon/index.html" "$dir/out/report-headon.html"
  "$bin" report "$dir/study" --out "$dir/report-study" >/dev/null 2>&1 &&
    cp "$dir/report-study/index.html" "$dir/out/report-study.html"
  rm -rf "$dir/report-headon" "$dir/report-study"
  ls "$dir" | wc -l
  ;;
diff)
  # The binary's own commit (a header field, a line of the report) is the one thing two builds must differ in.
  norm() { sed -E 's/("software_commit": ")[0-9a-f]{12}(-dirty)?"/\1C"/; s/(pavtrainer [0-9.]+ \()[0-9a-f]{12}(-dirty)?\)/\1C)/g' "$1"; }
  rm -rf "$dir.new"
  bash "$0" record "$bin" "$dir.new" >/dev/null
  bad=0
  while IFS= read -r s; do
    n=${s#"$dir"/}
    if [ ! -f "$dir.new/$n" ]; then
      echo "GONE      $n"; bad=1
    elif cmp -s <(norm "$s") <(norm "$dir.new/$n"); then
      echo "same      $n (bytes)"
    elif python3 "$root/scripts/compare_sessions.py" "$s" "$dir.new/$n" >"$dir.new/$n.diff"; then
      echo "same      $n (values; the bytes differ)"; bad=1
    else
      echo "DIFFERS   $n"; cat "$dir.new/$n.diff"; bad=1
    fi
  done < <(cd "$dir" && find . -name '*.json' -path '*' ! -path './out/*' -exec grep -l '"pavtrainer-session"' {} + | sed 's|^\./|'"$dir"'/|' | sort)
  for t in "$dir"/out/*; do
    n=out/$(basename "$t")
    # (the folder's own name, DIR or DIR.new, is printed in some: compared as DIR)
    if cmp -s <(norm "$t") <(norm "$dir.new/$n" | sed "s|$dir.new|$dir|g"); then echo "same      $n"; else
      echo "DIFFERS   $n"; diff <(norm "$t") <(norm "$dir.new/$n" | sed "s|$dir.new|$dir|g") | head -20; bad=1
    fi
  done
  exit $bad
  ;;
check)
  bad=0
  for s in "$dir"/*.json; do
    if out=$("$bin" replay "$s" 2>&1); then
      echo "same      $(basename "$s"): $out"
    else
      echo "DIFFERS   $(basename "$s"): $out"
      bad=1
    fi
  done
  exit $bad
  ;;
esac
