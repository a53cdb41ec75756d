#!/usr/bin/env bash
# The fuzz campaign of issue 12 in shards: SHARDS independent streams of CASES generated inputs
# each (seeds FIRST_SEED, FIRST_SEED+1, ...), one after another, through the library pipeline
# (parse -> validate -> show-model round trip -> assemble -> statics, 1 in 250 a periodic run;
# one input in five a planetary model, 1 in 25 of those run and its modes computed), then
# CLI_CASES inputs through every subcommand of the binary (fuzz_cli.rs campaign). Defaults:
# 5 x 200 000 = 10^6 library inputs and 10 000 CLI runs. A shard that fails stops the campaign
# with its findings printed; re-run one shard with FIRST_SEED=s SHARDS=1.
#
#   nice -n 19 bash bench/fuzz_campaign.sh 2>&1 | tee /tmp/fuzz.log
set -euo pipefail
SHARDS=${SHARDS:-5}
CASES=${CASES:-200000}
FIRST_SEED=${FIRST_SEED:-3001}
CLI_CASES=${CLI_CASES:-10000}
cd "$(dirname "$0")/.."
for ((i = 0; i < SHARDS; i++)); do
    seed=$((FIRST_SEED + i))
    echo "== shard $((i + 1))/$SHARDS: seed $seed, $CASES inputs ($(date -u +%T), $(uptime | sed 's/.*load/load/'))"
    FUZZ_SEED=$seed FUZZ_CASES=$CASES cargo test --release -q -p epicyclic --test fuzz_pipeline \
        campaign_of_a_million_inputs -- --ignored --nocapture
done
if ((CLI_CASES > 0)); then
    echo "== CLI: $CLI_CASES inputs over every subcommand ($(date -u +%T))"
    FUZZ_CASES=$CLI_CASES FUZZ_SEED=$FIRST_SEED cargo test --release -q -p epicyclic-cli --test fuzz_cli \
        cli_campaign -- --ignored --nocapture
fi
echo "== done $(date -u +%T)"
