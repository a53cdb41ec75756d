#!/usr/bin/env bash
# Side-by-side baseline: `epicyclic mc` on one thread against the same pipeline in numpy,
# vectorised over samples, on one core (OMP/BLAS threads pinned to 1). Own virtual environment.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import numpy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet numpy scipy
fi
(cd "$root" && cargo build --release -q -p epicyclic-cli)
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
cd "$root"
exec "$venv/bin/python" "$here/mc_numpy_baseline.py" --binary "$root/target/release/epicyclic" "$@"
