#!/usr/bin/env bash
# Side-by-side baseline of `epicyclic mc` on one core (OMP/BLAS threads pinned to 1), default
# train, examples/tolerances-fixed-6um.toml (the MC4 setting), 200 000 samples unless --samples:
#   (1) the library path per sample: records in memory on one thread, no summary, no I/O
#       (crates/epicyclic/examples/mc_throughput.rs);
#   (2) the whole command `epicyclic mc --threads 1` with CSV records and the summary;
#   (3) the same pipeline in numpy, vectorised over samples (bench/mc_numpy_baseline.py, which
#       checks that its LSCs equal the Rust records), and the ratios numpy / (1) and numpy / (2).
# Own virtual environment for numpy. Run it on an idle machine: the figures are wall times.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c "import numpy" 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet numpy scipy
fi
(cd "$root" && cargo build --release -q -p epicyclic-cli && cargo build --release -q -p epicyclic --example mc_throughput)
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
cd "$root"
samples=200000
tolerances=examples/tolerances-fixed-6um.toml
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --samples) samples="${args[$((i + 1))]}" ;;
    --tolerances) tolerances="${args[$((i + 1))]}" ;;
  esac
done
uptime
library="$("$root/target/release/examples/mc_throughput" "$tolerances" "$samples")"
echo "(1) $library"
library_us="$(sed -E 's/.* wall = ([0-9.]+) us\/sample.*/\1/' <<<"$library")"
exec "$venv/bin/python" "$here/mc_numpy_baseline.py" --binary "$root/target/release/epicyclic" \
  --library-us "$library_us" "$@"
