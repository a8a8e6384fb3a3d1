#!/usr/bin/env bash
# The independent-peer checks, end to end:
#
#   tests/peers/run.sh            venv (pinned peers), regenerate the fixtures from the engine's
#                                 datasets under the default CPU dispatch and under narrowed
#                                 ones (numpy's NPY_DISABLE_CPU_FEATURES, OPENBLAS_CORETYPE), diff
#                                 each against the committed ones within the bounds they state,
#                                 run the Rust check
#   tests/peers/run.sh --update   the same, but write the regenerated fixtures into
#                                 tests/peers/fixtures instead of diffing (then review `git diff`)
#   tests/peers/run.sh --no-rust  skip the final `cargo test --test peers`
#   tests/peers/run.sh --venv-only  only create (or check) the pinned venv; prints its path
#
# Fails if a peer package does not install, if a fixture is stale (its inputs are no longer
# what the engine generates, or a peer's value moved past the bound the fixture states for
# it, under any of the dispatch settings), or if the engine disagrees with a peer
# (tests/tests/peers.rs). The venv lives in $CARGO_TARGET_DIR/peers-venv (default target/)
# and is rebuilt only when requirements.txt or the Python version changes. Needs python3
# with venv and pip, and PyPI; no standard input.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
cd "$ROOT"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
PYTHON="${PYTHON:-python3}"
VENV="$CARGO_TARGET_DIR/peers-venv"
DATA="$CARGO_TARGET_DIR/peers-data"
FRESH="$CARGO_TARGET_DIR/peers-fixtures"

update=0
rust=1
venv_only=0
for arg in "$@"; do
  case "$arg" in
    --update) update=1 ;;
    --no-rust) rust=0 ;;
    --venv-only) venv_only=1 ;;
    *) echo "run.sh: unknown argument '$arg'" >&2; exit 2 ;;
  esac
done

say() { printf '\n--> %s\n' "$*" >&2; }
t0=$(date +%s)
lap() { echo "    ($(($(date +%s) - t0)) s so far)" >&2; }

# ---- the pinned peers
want="$(cat "$HERE/requirements.txt" | sha256sum | cut -c1-16)-$("$PYTHON" -c 'import sys; print("%d.%d.%d" % sys.version_info[:3])')"
if [ ! -x "$VENV/bin/python" ] || [ "$(cat "$VENV/.stamp" 2>/dev/null)" != "$want" ]; then
  say "creating $VENV with the pinned peers (tests/peers/requirements.txt)"
  rm -rf "$VENV"
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --only-binary :all: \
    -r "$HERE/requirements.txt" </dev/null
  "$VENV/bin/python" -m pip check
  echo "$want" >"$VENV/.stamp"
  lap
else
  say "using $VENV"
fi
if [ "$venv_only" = 1 ]; then
  echo "$VENV"
  exit 0
fi

# ---- the engine's datasets
say "writing the engine's datasets to $DATA"
cargo run --quiet --release -p inloop-bench --bin bench-data -- "$DATA" </dev/null
lap

# ---- the peers' reference values
# generate LABEL [VAR=VALUE ...]: the fixtures regenerated under the given environment (the
# dispatch it narrows), with the kernels numpy and OpenBLAS then use printed first.
generate() {
  local label="$1" out="$FRESH/$1"
  shift
  say "regenerating the fixtures into $out ($label${*:+: $*})"
  rm -rf "$out"
  env "$@" MPLBACKEND=Agg PYTHONHASHSEED=0 "$VENV/bin/python" "$HERE/dispatch.py" </dev/null
  env "$@" MPLBACKEND=Agg PYTHONHASHSEED=0 "$VENV/bin/python" "$HERE/generate.py" --data "$DATA" --out "$out" </dev/null
  lap
}
rm -rf "$FRESH"
generate default

if [ "$update" = 1 ]; then
  say "updating tests/peers/fixtures"
  mkdir -p "$HERE/fixtures"
  rm -f "$HERE"/fixtures/*.json
  cp "$FRESH"/default/*.json "$HERE/fixtures/"
  git -C "$ROOT" status --short -- tests/peers/fixtures || true
else
  say "checking that the comparison refuses a value moved past its bound"
  "$VENV/bin/python" "$HERE/compare.py" --self-test "$HERE/fixtures"
  say "diffing against the committed fixtures"
  "$VENV/bin/python" "$HERE/compare.py" --label default "$FRESH/default" "$HERE/fixtures"
  # Other CPUs reproduced on this one: numpy's SIMD dispatch narrowed (what a machine without
  # AVX-512, or with only the x86-64 baseline, runs) and OpenBLAS pinned to an older core
  # type (only ones this CPU can execute). Each must pass within the same bounds.
  avx512="AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL"
  above_baseline="SSSE3 SSE41 POPCNT SSE42 AVX F16C FMA3 AVX2 $avx512"
  if grep -qw avx2 /proc/cpuinfo 2>/dev/null; then
    generate no-avx512 NPY_DISABLE_CPU_FEATURES="$avx512" OPENBLAS_CORETYPE=Haswell
    "$VENV/bin/python" "$HERE/compare.py" --label no-avx512 "$FRESH/no-avx512" "$HERE/fixtures"
  fi
  generate baseline NPY_DISABLE_CPU_FEATURES="$above_baseline" OPENBLAS_CORETYPE=Prescott
  "$VENV/bin/python" "$HERE/compare.py" --label baseline "$FRESH/baseline" "$HERE/fixtures"
fi

# ---- the engine against the peers
if [ "$rust" = 1 ]; then
  say "cargo test --release -p inloop-tests --test peers"
  cargo test --release -p inloop-tests --test peers -- --nocapture --test-threads 1 </dev/null
fi
say "peer checks done in $(($(date +%s) - t0)) s"
