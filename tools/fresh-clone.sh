#!/usr/bin/env bash
# A newcomer's first run: clone the repository into an empty directory and run
# `./build.sh test` there as the README says, with nothing of this checkout's build state:
# the clone's own empty target directory (so every crate, the wasm, the peers' venv and the
# hosts are built from nothing) and an empty npm cache. Tools installed system-wide or in
# ~/.cargo/bin (wasm-pack, wasm-bindgen-cli, mdBook, Chromium) are used where they are, as
# a newcomer's machine would; each install that build.sh performs is timed like a stage.
#
#   tools/fresh-clone.sh [--keep] [REPOSITORY]   (default REPOSITORY: this checkout's HEAD)
#
# Prints every install's and every stage's time (from build.sh's "==>" lines) and the
# total, and exits with build.sh test's status. Not part of CI (it rebuilds everything);
# the README's set-up section quotes its last result.
set -euo pipefail

keep=0
if [ "${1:-}" = --keep ]; then keep=1; shift; fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
repo="${1:-$here}"

dir="$(mktemp -d "${TMPDIR:-/tmp}/inloop-fresh.XXXXXX")"
cleanup() { [ "$keep" = 1 ] && echo "fresh-clone: kept $dir" >&2 || rm -rf "$dir"; }
trap cleanup EXIT

echo "fresh-clone: cloning $repo into $dir/inloop"
git clone --quiet "$repo" "$dir/inloop"
commit="$(git -C "$dir/inloop" log -1 --format='%h %s' | cut -c1-100)"
echo "fresh-clone: at $commit"

# Nothing of this shell's build state reaches the clone.
unset CARGO_TARGET_DIR CARGO_BUILD_TARGET_DIR RUSTFLAGS
export npm_config_cache="$dir/npm-cache"
export CI=true

log="$dir/build.log"
start=$(date +%s)
status=0
# Each line stamped with the seconds since the start, so the "==>" lines time the steps.
(cd "$dir/inloop" && ./build.sh test </dev/null 2>&1) |
  while IFS= read -r line; do printf '%s\t%s\n' "$(($(date +%s) - start))" "$line"; done |
  tee "$log" | cut -f2- || status=$? # pipefail: build.sh's own status
end=$(date +%s)

echo
echo "fresh-clone: steps of ./build.sh test from an empty clone (seconds)"
awk -F'\t' -v end="$((end - start))" '
  $2 ~ /^==> / { if (name != "") printf "  %6d  %s\n", $1 - t, name; name = substr($2, 5); t = $1 }
  END { if (name != "") printf "  %6d  %s\n", end - t, name }' "$log"
printf '  %6d  total (%s)\n' "$((end - start))" "$( [ "$status" = 0 ] && echo passed || echo FAILED)"
exit "$status"
