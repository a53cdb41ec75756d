#!/usr/bin/env bash
# Monte Carlo soak (issue 12): SIGKILL a running `epicyclic mc --out DIR` at 100 random moments
# per record format (Parquet, CSV), resuming each time, and check every file of the directory is
# byte-identical to an uninterrupted run with every sample index exactly once. The 10-kill
# versions run in the normal tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release -p epicyclic-cli --test mc_soak -- --ignored --nocapture
