#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time over a seed corpus (good and bad fixtures
# with the given extensions). Fails when the fuzzer finds a crash, leak or timeout.
#   run_fuzzer.sh FUZZER SECONDS SEED_DIR EXT...
# Crash, leak, OOM and timeout inputs are kept in $FUZZ_ARTIFACTS (default: fuzz-artifacts/
# beside the fuzzer binary), named by the fuzzer, to reproduce with `FUZZER FILE`.
set -euo pipefail
fuzzer=$1 seconds=$2 seeds=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/corpus"
for ext in "$@"; do
  find "$seeds" -type f -name "*$ext" -exec cp {} "$work/corpus/" \; 2>/dev/null || true
done
artifacts=${FUZZ_ARTIFACTS:-$(dirname "$fuzzer")/fuzz-artifacts}
mkdir -p "$artifacts"
cd "$work"
# -seed fixes the mutation sequence; -timeout catches hangs; -rss_limit_mb catches blow-ups.
exec "$fuzzer" -seed=1 -artifact_prefix="$artifacts/$(basename "$fuzzer")-" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
     -print_final_stats=1 "$work/corpus"
