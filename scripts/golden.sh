#!/usr/bin/env bash
# Structure changes must not change results. Records every shipped scenario (and the pilot scripts on the
# head-on case) with one pavtrainer binary into a folder:
#   bash scripts/golden.sh record OLD_PAVTRAINER DIR
# then replays each recorded session with another binary and names the first differing field of any that
# diverges (exit 1 if one does):
#   bash scripts/golden.sh check NEW_PAVTRAINER DIR
# or records them all again with the other binary into DIR.new and lists, field by field, every value of the
# frames, events and summary that differs (scripts/compare_sessions.py):
#   bash scripts/golden.sh diff NEW_PAVTRAINER DIR
set -uo pipefail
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
    fly "headon-$n" --scenario "$sc/paper-headon.json" --pilot "script:$p" --participant 1 --duration 20
  done
  for e in forward-backward left-right up-down; do
    "$bin" experiment --scenario "$sc/experiment-$e.json" --record "$dir/experiment-$e.json" >/dev/null ||
      echo "FAILED experiment-$e"
  done
  ls -la "$dir"
  ;;
diff)
  bash "$0" record "$bin" "$dir.new" >/dev/null
  bad=0
  for s in "$dir"/*.json; do
    n=$(basename "$s")
    if python3 "$root/scripts/compare_sessions.py" "$s" "$dir.new/$n" >"$dir.new/$n.diff"; then
      echo "same      $n"
    else
      echo "DIFFERS   $n"; cat "$dir.new/$n.diff"; bad=1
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
