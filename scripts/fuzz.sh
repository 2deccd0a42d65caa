#!/usr/bin/env bash
# A long fuzz session: the fuzz test of `cargo test` (tests/integration/fuzz.rs) with many
# more mutated scenes, in release mode, and the binary under a memory limit.
#
#   scripts/fuzz.sh [CASES] [SEED]      default 100000 cases, a seed from the clock
#
# A failing input is saved in target/fuzz-failures/ and the seed is printed, so that
#   RAYSCOPE_FUZZ_SEED=SEED RAYSCOPE_FUZZ_CASES=CASES RAYSCOPE_FUZZ_ONLY=N cargo test --release --test integration fuzz
# reproduces case N alone.
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-100000}
seed=${2:-$(date +%s)}
echo "fuzz: $cases cases, seed $seed"
RAYSCOPE_FUZZ_SEED=$seed RAYSCOPE_FUZZ_CASES=$cases RAYSCOPE_FUZZ_BINARY_CASES=$((cases / 50 + 40)) \
  cargo test --release --test integration fuzz -- --nocapture
