#!/usr/bin/env bash
# Sweep soak (issue 12): SIGKILL a running `epicyclic sweep` at 100 random moments, resuming each
# time, and check the final files are byte-identical to an uninterrupted run with no row lost or
# duplicated. The 10-kill version runs in the normal tests.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release -p epicyclic-cli --test sweep_soak -- --ignored --nocapture
