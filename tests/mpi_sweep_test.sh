#!/usr/bin/env bash
# The MPI sweep with 2 ranks writes the same CSV as the single-process sweep.
# usage: mpi_sweep_test.sh GYMSIM MPIEXEC MODELS_DIR
set -euo pipefail
gymsim=$1 mpiexec=$2 models=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
args=(sweep "$models/scenarios/free-grm1-case1.xml" --vary initial.qvel.0=7:8:5 --vary initial.qvel.2=4.3:4.5:2
      --duration 5 --threads 1)
"$gymsim" "${args[@]}" -o "$dir/single.csv" 2>/dev/null
# as root (CI), OpenMPI needs to be told; two ranks may share the cores
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$gymsim" "${args[@]}" -o "$dir/mpi.csv" \
  >"$dir/out" 2>"$dir/err" || { cat "$dir/err"; exit 1; }
# rank 0's summary counts the ranks that ran (the progress header goes to a terminal only)
grep -q '"ranks": 2' "$dir/out" || { echo "FAIL: no second rank ran"; cat "$dir/out" "$dir/err"; exit 1; }
if cmp -s "$dir/single.csv" "$dir/mpi.csv"; then
  echo "1 passed, 0 failed: 2-rank MPI sweep equals the single-process sweep ($(($(wc -l <"$dir/mpi.csv") - 1)) rows)"
else
  echo "FAIL: the CSVs differ"; diff "$dir/single.csv" "$dir/mpi.csv" | head; exit 1
fi
