#!/usr/bin/env bash
# The issue's third speed goal: 10^6 samples of the default train with the MC4 tolerances and
# their records written to Parquet, on 2 threads, wall time (goal < 2 s). Prints wall, user and
# system time of the whole command and the size of the chunk files. Run it on an idle machine.
#   bash bench/mc_parquet_1e6.sh [--samples N] [--threads T]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
samples=1000000
threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --samples) samples="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
(cd "$root" && cargo build --release -q -p epicyclic-cli)
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
uptime
cd "$root"
/usr/bin/time -f "epicyclic mc, $samples samples, Parquet records, $threads threads: %e s wall, %U s user, %S s sys" \
  "$root/target/release/epicyclic" mc --tolerances examples/tolerances-fixed-6um.toml --samples "$samples" \
  --seed 2026 --out "$out/run" --threads "$threads" --format json >/dev/null
echo "chunk files: $(du -sh "$out/run/chunks" | cut -f1) in $(ls "$out/run/chunks" | wc -l) files"
