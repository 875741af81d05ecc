#!/usr/bin/env bash
# Coverage-guided fuzzing of the core's parsers and the env's step (fuzz/: cargo-fuzz, libFuzzer;
# the nightly toolchain). Called by scripts/test.sh with a short time per target; run it longer by
# hand:
#     bash scripts/fuzz.sh [SECONDS] [TARGET ...]     # default 15 s each, every target
# Each target starts from its seed corpus (fuzz/corpus/TARGET, in the repository) and grows its own
# in fuzz/corpus-run/TARGET (not committed); every input that once failed (fuzz/regressions/TARGET)
# is run first. A panic, a failed check, a timeout (10 s for one input) or a memory blow-up (2 GB)
# fails the run and leaves the input in fuzz/artifacts/TARGET. Without nightly or cargo-fuzz it
# says so and skips (cargo-fuzz takes minutes to build, so this script does not install it:
# `cargo install cargo-fuzz`).
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs=${1:-15}
shift || true
cargo fmt --check  # the fuzz workspace is outside the root's `cargo fmt --all`
if ! rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    echo "fuzz: skipped: no nightly toolchain (rustup toolchain install nightly), which cargo-fuzz needs"
    exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz: skipped: cargo-fuzz is not installed (cargo install cargo-fuzz)"
    exit 0
fi
td=()
if [ -n "${CARGO_TARGET_DIR:-}" ]; then td=(--target-dir "$CARGO_TARGET_DIR/fuzz"); fi
if [ $# -gt 0 ]; then targets=("$@"); else mapfile -t targets < <(cargo fuzz list); fi
cargo +nightly fuzz build "${td[@]}" 2>&1 | tail -1
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for t in "${targets[@]}"; do
    if compgen -G "regressions/$t/*" >/dev/null; then
        cargo +nightly fuzz run "${td[@]}" "$t" regressions/"$t"/* >"$log" 2>&1 || { tail -40 "$log"; echo "fuzz: $t: a regression input fails"; exit 1; }
    fi
    mkdir -p "corpus-run/$t"
    if ! cargo +nightly fuzz run "${td[@]}" "$t" "corpus-run/$t" "corpus/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 >"$log" 2>&1; then
        tail -40 "$log"
        echo "fuzz: $t failed; the input is in fuzz/artifacts/$t (make it a regression test: fuzz/README.md)"
        exit 1
    fi
    stat() { awk -v k="$1" '$1 == k {print $2}' "$log"; }
    done_field() { awk -v k="$1" '$2 == "DONE" {for (i = 3; i < NF; i++) if ($i == k) print $(i + 1)}' "$log"; }
    cov=$(done_field cov:)
    ft=$(done_field ft:)
    echo "fuzz: $t: $(stat stat::number_of_executed_units:) runs in ${secs} s ($(stat stat::average_exec_per_sec:) execs/s)," \
         "coverage ${cov:-?} edges, ${ft:-?} features, corpus $(find "corpus-run/$t" -type f | wc -l) inputs, no failure"
done
