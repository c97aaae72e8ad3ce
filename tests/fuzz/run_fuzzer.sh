#!/bin/sh
# A short seeded libFuzzer run from the committed seeds, as a test: the target builds, and the
# inputs it derives in RUNS executions crash nothing, hang nothing (10 s each) and allocate no
# more than 1 GiB. A failing input is kept in ARTIFACTS; rerun it with `FUZZER FILE`.
# usage: run_fuzzer.sh FUZZER RUNS ARTIFACTS SEED_DIR...
set -eu
fuzzer=$1 runs=$2 artifacts=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$artifacts"
# New inputs go to the first (scratch) folder; the seed folders are only read.
exec "$fuzzer" -seed=1 -runs="$runs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -artifact_prefix="$artifacts/" -print_final_stats=1 "$work" "$@"
