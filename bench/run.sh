#!/usr/bin/env bash
# The peers' timings on the engine's benchmark data (bench/peers.py):
#
#   bench/run.sh [--quick] [--only a,b,...] [--out FILE]
#
# Reuses the pinned venv of the peer checks ($CARGO_TARGET_DIR/peers-venv, from
# tests/peers/run.sh --venv-only), adds bench/requirements.txt (jax + dynamax) to it once,
# writes the engine's datasets with the bench-data binary (inloop-bench), and runs bench/peers.py, which
# writes $CARGO_TARGET_DIR/peers-bench.json. No standard input.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
cd "$ROOT"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
DATA="$CARGO_TARGET_DIR/peers-data"

VENV="$("$ROOT/tests/peers/run.sh" --venv-only | tail -1)"
want="$(sha256sum <"$HERE/requirements.txt" | cut -c1-16)-$(cat "$VENV/.stamp")"
if [ "$(cat "$VENV/.bench-stamp" 2>/dev/null)" != "$want" ]; then
  echo "--> adding bench/requirements.txt to $VENV" >&2
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --only-binary :all: \
    -r "$HERE/requirements.txt" </dev/null
  "$VENV/bin/python" -m pip check
  echo "$want" >"$VENV/.bench-stamp"
fi

cargo run --quiet --release -p inloop-bench --bin bench-data -- "$DATA" </dev/null >/dev/null
MPLBACKEND=Agg "$VENV/bin/python" "$HERE/peers.py" --data "$DATA" \
  --out "$CARGO_TARGET_DIR/peers-bench.json" "$@" </dev/null
