#!/usr/bin/env bash
# Run the LAMMPS granular comparison (needs Debian's lammps: apt-get install lammps).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
cd "$work"
/usr/bin/python3 "$here/make_lammps_data.py" granular.data
for t in 1 2; do
  echo "== LAMMPS, OMP_NUM_THREADS=$t (MPI ranks: 1)"
  OMP_NUM_THREADS=$t lmp -in "$here/lammps_granular.in" -log none -screen none -echo none > /dev/null 2>&1 || true
  OMP_NUM_THREADS=$t lmp -in "$here/lammps_granular.in" -log log.lammps > out.txt 2>&1
  grep -E "Loop time|Performance" log.lammps
done
if command -v mpirun >/dev/null; then
  echo "== LAMMPS, 2 MPI ranks"
  mpirun --allow-run-as-root -np 2 lmp -in "$here/lammps_granular.in" -log log2.lammps > out2.txt 2>&1 || true
  grep -E "Loop time|Performance" log2.lammps || true
fi
