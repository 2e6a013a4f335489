#!/usr/bin/env bash
# Bounded fuzz run of both targets (default 60 s each). Needs a nightly toolchain and
# cargo-fuzz (`cargo install cargo-fuzz`); not part of CI. New corpus entries land in
# corpus/<target>/ — commit them; a crash is written to artifacts/<target>/.
set -euo pipefail
cd "$(dirname "$0")"
secs="${1:-60}"
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
for t in grid_parser design_validation; do
    mkdir -p "corpus/$t"
    cargo +nightly fuzz run "$t" "corpus/$t" -- -max_total_time="$secs" -max_len=4096
done
