#!/usr/bin/env bash
# The batch contract on real schedulers (issue 14, docs/studies.md): a tiny study (assets/studies/tiny.json: 4
# cells of 3 s) run as a Slurm job array on a one-node cluster started here (slurmctld + slurmd, munge,
# proctrack/linuxproc, task/none: scripts/slurm_cluster.sh) and through GNU parallel; each results folder's
# sessions and pilot scripts must be byte-identical to `pavtrainer batch --jobs 2`'s. Idempotent (a fresh
# folder each run, the cluster's daemons stopped at the end, whatever happens). About 30 s.
#   bash scripts/scheduler_test.sh [build/trainer/pavtrainer]
# PAV_SKIP_SLURM=1 runs the GNU parallel part alone.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
EXE="$(cd "$ROOT" && realpath "${1:-build/trainer/pavtrainer}")"
STUDY="$ROOT/assets/studies/tiny.json"
WORK="$(mktemp -d /tmp/pav-scheduler-test.XXXXXX)"
CLUSTER="$WORK/cluster"
export SOURCE_DATE_EPOCH=1765000000  # the header's created_utc: the same bytes from every run
passed=0
failed=0

need=()
for p in parallel slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "==> installing: ${need[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${need[@]}" >/dev/null
fi

cleanup() {
  bash "$ROOT/scripts/slurm_cluster.sh" stop "$CLUSTER" || true
  rm -rf "$WORK"
}
trap cleanup EXIT

same() {  # same NAME DIR: DIR's sessions and pilots are the reference's bytes
  local name="$1" d="$2" bad=0
  for f in "$WORK"/ref/sessions/* "$WORK"/ref/pilots/*.json; do  # the cells: .json.zst (batch's default)
    local rel="${f#"$WORK"/ref/}"
    if ! cmp -s "$f" "$d/$rel"; then
      echo "FAIL $name: $rel differs from --jobs 2's (or is missing)"
      bad=1
    fi
  done
  local n_ref n
  n_ref="$(ls "$WORK"/ref/sessions | wc -l)"
  n="$(ls "$d"/sessions 2>/dev/null | wc -l)"
  [ "$n" = "$n_ref" ] || { echo "FAIL $name: $n sessions, --jobs 2 made $n_ref"; bad=1; }
  if [ $bad = 0 ]; then
    echo "ok   $name: $n_ref sessions byte-identical to --jobs 2's"
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
  fi
}

cd "$WORK"
"$EXE" batch "$STUDY" --out ref --jobs 2 >/dev/null
N="$("$EXE" batch "$STUDY" --print-count)"

# GNU parallel: one `--index {}` per cell.
seq 0 $((N - 1)) | parallel --will-cite -j2 "$EXE" batch "$STUDY" --out par --index {} >/dev/null
same "GNU parallel" "$WORK/par"

if [ "${PAV_SKIP_SLURM:-0}" != 1 ]; then
  bash "$ROOT/scripts/slurm_cluster.sh" start "$CLUSTER"
  eval "$(bash "$ROOT/scripts/slurm_cluster.sh" env "$CLUSTER")"
  "$EXE" batch "$STUDY" --out slurm --slurm >/dev/null
  # --wait: sbatch returns when every array task has ended (non-zero if one failed).
  if timeout 300 sbatch --wait --quiet "$WORK/slurm/batch.sbatch"; then
    same "Slurm job array (node $(sinfo -h -o '%N'), $N tasks)" "$WORK/slurm"
    rows="$(sqlite3 "$WORK/slurm/study.sqlite" "SELECT COUNT(*) FROM cells WHERE status = 'done'")"
    if [ "$rows" = "$N" ]; then
      echo "ok   Slurm study index: $rows cells done"
      passed=$((passed + 1))
    else
      echo "FAIL Slurm study index: $rows of $N cells done"
      failed=$((failed + 1))
    fi
  else
    echo "FAIL Slurm: sbatch --wait failed; logs:"
    tail -n 20 "$WORK"/slurm/logs/* "$CLUSTER"/log/*.log || true
    failed=$((failed + 1))
  fi
fi
echo "scheduler: $passed passed, $failed failed"
[ "$failed" = 0 ]
