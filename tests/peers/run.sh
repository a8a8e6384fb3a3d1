#!/usr/bin/env bash
# The independent-peer checks, end to end:
#
#   tests/peers/run.sh            venv (pinned peers), regenerate the fixtures from the engine's
#                                 datasets, diff them against the committed ones, run the Rust check
#   tests/peers/run.sh --update   the same, but write the regenerated fixtures into
#                                 tests/peers/fixtures instead of diffing (then review `git diff`)
#   tests/peers/run.sh --no-rust  skip the final `cargo test --test peers`
#   tests/peers/run.sh --venv-only  only create (or check) the pinned venv; prints its path
#
# Fails if a peer package does not install, if a fixture is stale (its inputs are no longer
# what the engine generates, or a peer's value moved), or if the engine disagrees with a peer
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
cargo run --quiet --release -p inloop-lab --example bench_data -- "$DATA" </dev/null
lap

# ---- the peers' reference values
say "regenerating the fixtures into $FRESH"
rm -rf "$FRESH"
MPLBACKEND=Agg PYTHONHASHSEED=0 "$VENV/bin/python" "$HERE/generate.py" --data "$DATA" --out "$FRESH" </dev/null
lap

if [ "$update" = 1 ]; then
  say "updating tests/peers/fixtures"
  mkdir -p "$HERE/fixtures"
  rm -f "$HERE"/fixtures/*.json
  cp "$FRESH"/*.json "$HERE/fixtures/"
  git -C "$ROOT" status --short -- tests/peers/fixtures || true
else
  say "diffing against the committed fixtures"
  "$VENV/bin/python" "$HERE/compare.py" "$FRESH" "$HERE/fixtures"
fi

# ---- the engine against the peers
if [ "$rust" = 1 ]; then
  say "cargo test --release -p inloop-tests --test peers"
  cargo test --release -p inloop-tests --test peers -- --nocapture --test-threads 1 </dev/null
fi
say "peer checks done in $(($(date +%s) - t0)) s"
