#!/usr/bin/env bash
# Regenerates tests/recording/ with the pinned `rosbags` (a venv under
# $CARGO_TARGET_DIR, default target/, as the peers' venv is). A tool, not a test stage:
# the fixture is committed, so `cargo test` needs no Python.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
VENV="${CARGO_TARGET_DIR:-$ROOT/target}/rosbags-venv"
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r tools/rosbags/requirements.txt </dev/null
"$VENV/bin/python" tools/rosbags/make_recording.py
