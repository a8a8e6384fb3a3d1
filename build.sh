#!/usr/bin/env bash
# inloop: build, serve and test the Chapter 25 engine and its web page.
#
#   ./build.sh serve [--port N]   install what is missing, build the wasm, serve web/ on 127.0.0.1
#   ./build.sh serve --hosts      the same for the hosts' site: the plain pages, the mdBook
#                                 book and the anywidget host (tests/hosts) built as the tests see them
#   ./build.sh build              install what is missing, build the wasm into web/pkg (and the
#                                 book seed's figures, web/book-data.json, for mdbook-inloop) and the
#                                 notebook bundle and Python wheel (python/: pip install ./python)
#   ./build.sh weights [ARGS...]  run the native trainer (inloop-train) with ARGS
#   ./build.sh bench [--quick]    time the engine natively, as wasm32 under Node and in Chromium,
#                                 and the peers (PyPI, in a venv) on the same work; one table,
#                                 bench/results.json and the README's "Speed and size" block
#   ./build.sh test               every check, in order, failing fast; ends with "N passed, N failed"
#   ./build.sh test --only a,b    only the named stages (listed below): a developer's shortcut
#
# Needs no standard input and may be run any number of times.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"

export CARGO_TERM_COLOR="${CARGO_TERM_COLOR:-never}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
export PATH="$HOME/.cargo/bin:$PATH"
export DEBIAN_FRONTEND=noninteractive

CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
WORK="$CARGO_TARGET_DIR/inloop-build"
mkdir -p "$WORK"

say() { printf '\n==> %s\n' "$*" >&2; }
die() { printf '\nbuild.sh: %s\n' "$*" >&2; exit 1; }

# ---------------------------------------------------------------- installs

APT_UPDATED=0
apt_install() {
  command -v apt-get >/dev/null || die "apt-get not found; install $* by hand"
  if [ "$APT_UPDATED" = 0 ]; then
    apt-get update -qq </dev/null
    APT_UPDATED=1
  fi
  apt-get install -y -qq "$@" </dev/null
}

# The wasm-bindgen version the CLI must match exactly: Cargo.lock's entry, or the
# "=x.y.z" pin in wasm/Cargo.toml when the lock file does not list it yet.
locked_wasm_bindgen() {
  local v=""
  [ -f Cargo.lock ] &&
    v=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
  [ -n "$v" ] || v=$(sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' wasm/Cargo.toml)
  echo "$v"
}

ensure_rust_tools() {
  command -v cargo >/dev/null || die "cargo not found: install Rust (rustup) first"
  if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    say "adding the wasm32-unknown-unknown target"
    rustup target add wasm32-unknown-unknown </dev/null
  fi
  if ! command -v wasm-pack >/dev/null; then
    say "installing wasm-pack (a few minutes, once)"
    cargo install wasm-pack </dev/null
  fi
  local want have
  want="$(locked_wasm_bindgen)"
  [ -n "$want" ] || die "no wasm-bindgen entry in Cargo.lock"
  have="$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)"
  if [ "$have" != "$want" ]; then
    say "installing wasm-bindgen-cli $want (found '${have:-none}'; a few minutes, once)"
    cargo install wasm-bindgen-cli --version "$want" --force </dev/null
  fi
}

ensure_node() {
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    say "installing node and npm"
    apt_install nodejs npm
  fi
}

# python3 with venv and pip, for the independent-peer checks and the peer benchmarks
# (their packages are PyPI wheels installed into a venv under $CARGO_TARGET_DIR).
ensure_python_venv() {
  if ! command -v python3 >/dev/null; then
    say "installing python3"
    apt_install python3 python3-venv
  fi
  if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    say "installing python3-venv"
    apt_install python3-venv
  fi
}

ensure_chromium() {
  if [ ! -x "$CHROMIUM" ]; then
    say "installing chromium"
    apt_install chromium
    [ -x "$CHROMIUM" ] || CHROMIUM="$(command -v chromium)"
  fi
}

# ---------------------------------------------------------------- builds

# The wasm modules built from inloop-wasm into web/, one entry each: its directory under
# web/ | its cargo features | inloop-lab's opt-level in it (empty: core's) | its gzip budget
# in KB | the budget's reason | an open overage (empty for none). build_web builds them,
# wasm_sizes and the size stage hold them to their budgets, copy_widget_files copies them
# and the bench records their sizes. A module over its budget fails the size stage, unless
# its last field names the open issue that owns the cut: then the stage prints the overage
# and goes on, and fails once the module is back under budget, so the mark cannot outlive
# the overage. The budget itself is never raised to pass.
WASM_MODULES=(
  "pkg|page||150|the page's: the trainer, the Tempering Lab and the Clinic's drawing, loaded with the page|"
  "pkg-clinic|clinic|z|150|the Clinic's worker's (its lab code runs there, its hot loops are core's), loaded with the page|"
  "pkg-grade|grade|z|180|the grade Worker's: fetched only by that Worker, when a grade starts, never while the page loads|"
)

# module_field ENTRY N: field N (1-6) of a WASM_MODULES entry.
module_field() { cut -d'|' -f"$2" <<<"$1"; }

# The directories under web/ of every module, separated by spaces.
module_dirs() {
  local entry dirs=""
  for entry in "${WASM_MODULES[@]}"; do dirs+="${dirs:+ }$(module_field "$entry" 1)"; done
  printf '%s' "$dirs"
}

# wasm_sizes: every module's size, raw and gzipped, against its budget; fails naming each
# module over its budget (the size stage; build_web prints the same lines).
wasm_sizes() {
  local entry dir budget open wasm raw gz over=0
  for entry in "${WASM_MODULES[@]}"; do
    dir="$(module_field "$entry" 1)"
    budget="$(module_field "$entry" 4)"
    open="$(module_field "$entry" 6)"
    wasm="web/$dir/inloop_wasm_bg.wasm"
    [ -f "$wasm" ] || { echo "wasm size: $wasm is missing (build_web first)" >&2; return 1; }
    raw=$(wc -c <"$wasm")
    gz=$(gzip -9 -c "$wasm" | wc -c)
    awk -v raw="$raw" -v gz="$gz" -v dir="web/$dir" -v budget="$budget" -v why="$(module_field "$entry" 5)" 'BEGIN {
      printf "wasm size (%s): %d bytes raw (%.1f KB), %d bytes gzip (%.1f KB; budget %d KB: %s)\n",
        dir, raw, raw / 1024, gz, gz / 1024, budget, why }'
    if [ "$gz" -gt $((budget * 1024)) ]; then
      awk -v gz="$gz" -v dir="web/$dir" -v budget="$budget" 'BEGIN {
        printf "wasm size: %s is over its budget: %.1f KB gzip (%d bytes) > %d KB\n",
          dir, gz / 1024, gz, budget }' >&2
      if [ -n "$open" ]; then
        echo "wasm size: web/$dir's overage is open, owned by $open: reported, not failed" >&2
      else
        over=1
      fi
    elif [ -n "$open" ]; then
      echo "wasm size: web/$dir is within its budget now: remove its open-overage mark ($open) from WASM_MODULES" >&2
      over=1
    fi
  done
  return "$over"
}

# Release settings for the wasm builds only (the native release profile is untouched):
# fat LTO, one codegen unit, stripped symbols (the name section alone is ~65 KB), and
# opt-level "z" for the glue, plotters and serde with "s" for inloop-core and inloop-lab,
# the numbers' hot loops: the page fits its 150 KB gzip budget and keeps its speed (README, "Speed and
# size"). INLOOP_WASM_OPT_LEVEL / INLOOP_WASM_CORE_OPT_LEVEL override them for experiments;
# INLOOP_WASM_LAB_OPT_LEVEL sets inloop-lab's (and inloop-files', which was the lab's
# until issue 17) apart (the Clinic's module takes "z": its lab code runs in a worker, its
# hot loops are core's).
# wasm-opt stays off (see wasm/Cargo.toml). Cargo features go in $WASM_FEATURES (which
# replace the crate's default features).
wasm_pack_release() {
  local core_opt="${INLOOP_WASM_CORE_OPT_LEVEL:-s}"
  local lab_opt="${INLOOP_WASM_LAB_OPT_LEVEL:-$core_opt}"
  [[ "$core_opt" =~ ^[0-3]$ ]] || core_opt="\"$core_opt\""
  [[ "$lab_opt" =~ ^[0-3]$ ]] || lab_opt="\"$lab_opt\""
  CARGO_PROFILE_RELEASE_OPT_LEVEL="${INLOOP_WASM_OPT_LEVEL:-z}" \
    CARGO_PROFILE_RELEASE_LTO=true \
    CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 \
    CARGO_PROFILE_RELEASE_STRIP=symbols \
    CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUSTFLAGS="$(wasm_rustflags)" \
    wasm-pack build "${WASM_CRATE:-wasm}" --release --no-typescript "$@" -- \
    --config "profile.release.package.inloop-core.opt-level=$core_opt" \
    --config "profile.release.package.inloop-lab.opt-level=$lab_opt" \
    --config "profile.release.package.inloop-files.opt-level=$lab_opt" \
    ${WASM_FEATURES:+--no-default-features --features "$WASM_FEATURES"} </dev/null
}

# The wasm32 code generation flags of the release builds: none by default; with
# INLOOP_WASM_SIMD=1, wasm simd128. vmath gives the same bits with and without it (its
# golden digests), but at the page's opt-level "s" simd128 measured slower under Node
# (README, "Speed and size"), so the page ships without it; the determinism stage checks
# whichever build ships.
wasm_rustflags() {
  if [ "${INLOOP_WASM_SIMD:-0}" = 1 ]; then printf '%s' "-C target-feature=+simd128"; fi
}

# Builds every module of WASM_MODULES into web/ (and the book's figures), once per
# `./build.sh test` run: the stages that need the modules (size, fuzz, mdbook, browser,
# notebook) each call it, and the first builds them for all.
build_web() {
  ensure_rust_tools
  if [ -n "${INLOOP_RUN:-}" ] && [ "$(cat "$WORK/web-built" 2>/dev/null)" = "$INLOOP_RUN" ]; then
    say "the wasm modules ($(module_dirs)) are built already in this run: reusing them"
    return 0
  fi
  rm -f "$WORK/web-built"
  local entry dir
  for entry in "${WASM_MODULES[@]}"; do
    dir="$(module_field "$entry" 1)"
    say "building the wasm module web/$dir (features $(module_field "$entry" 2))"
    INLOOP_WASM_LAB_OPT_LEVEL="${INLOOP_WASM_LAB_OPT_LEVEL:-$(module_field "$entry" 3)}" \
      WASM_FEATURES="$(module_field "$entry" 2)" wasm_pack_release --target web --out-dir "../web/$dir"
    rm -f "web/$dir/.gitignore" "web/$dir/package.json" "web/$dir/README.md"
  done
  wasm_sizes || true
  build_book_data
  [ -z "${INLOOP_RUN:-}" ] || printf '%s' "$INLOOP_RUN" >"$WORK/web-built"
}

# The book seed's figures for the mdBook preprocessor (web/book-data.json, ignored by git):
# the Clinic's claim views on seed 25, its table and the widgets' constants, computed by
# the page's own code natively (wasm/examples/book_data.rs); mdbook-inloop embeds them with
# the wasm, to write each inline figure into the page at build time.
build_book_data() {
  cargo run --quiet --release -p inloop-wasm --example book_data -- web/book-data.json </dev/null
}

# mdBook, pinned, for the book host (tests/hosts/book); installed once, without its
# serve and watch features (the browser tests serve the built site themselves).
MDBOOK_VERSION=0.5.4
ensure_mdbook() {
  if [ "$(mdbook --version 2>/dev/null | awk '{print $2}')" != "v$MDBOOK_VERSION" ]; then
    say "installing mdBook $MDBOOK_VERSION (a few minutes, once)"
    cargo install mdbook --version "$MDBOOK_VERSION" --locked --no-default-features --features search </dev/null
  fi
}

# The widgets' files a host serves (what the npm package holds): the entry point, the
# stylesheet, the element, library and anywidget modules and the three wasm builds.
copy_widget_files() {
  local dest="$1"
  rm -rf "$dest"
  mkdir -p "$dest"
  local dir
  cp -r web/inloop.mjs web/widgets.css web/elements web/lib web/anywidget "$dest/"
  for dir in $(module_dirs); do cp -r "web/$dir" "$dest/"; done
  # The notebook bundle's stand-in for lib/assets.mjs exists only at bundling time.
  rm -f "$dest/lib/assets-inline.mjs"
}

# The mdBook preprocessor (mdbook-inloop/, build_web first: its build embeds web/'s
# output), installed as an author installs it, into $WORK/mdbook-inloop/bin (put first on
# PATH, so mdBook finds it by its name).
install_preprocessor() {
  cargo install --quiet --locked --path mdbook-inloop --root "$WORK/mdbook-inloop" --force </dev/null
  export PATH="$WORK/mdbook-inloop/bin:$PATH"
}

# The hosts' site, $WORK/hosts (build_web first): the widgets' files as inloop/, the plain
# pages (tests/hosts/plain) with the clinic example's figures as their fallback images, the
# anywidget host (tests/hosts/anywidget) and the author's example book (tests/hosts/book),
# built by mdBook through the preprocessor alone (its [preprocessor.inloop] table), from a
# copy, since the preprocessor writes the widgets' files into the book's src/inloop/.
build_hosts() {
  ensure_mdbook
  install_preprocessor
  local hosts="$WORK/hosts"
  say "building the hosts (plain HTML, anywidget, mdBook) into $hosts"
  rm -rf "$hosts" "$WORK/book-src"
  mkdir -p "$hosts"
  copy_widget_files "$hosts/inloop"
  cp -r tests/hosts/plain tests/hosts/anywidget "$hosts/"
  cargo run --quiet --release -p inloop-lab --example clinic -- --svg "$hosts/plain/figures" >/dev/null </dev/null
  cp -r tests/hosts/book "$WORK/book-src"
  mdbook build "$WORK/book-src" --dest-dir "$hosts/book" </dev/null
}

# The notebook bundle (build_web first): tools/notebook/bundle.mjs builds the three widgets
# into one ES module with the wasm and the workers' code inside, for anywidget hosts, and
# writes it into the Python package's source (python/inloop_widgets/static/widgets.mjs,
# ignored by git: a build output, never committed).
build_notebook_bundle() {
  ensure_node
  (cd tools/notebook && npm ci --no-audit --no-fund --loglevel=error) </dev/null
  node tools/notebook/bundle.mjs web python/inloop_widgets/static/widgets.mjs </dev/null
}

# The Python package's wheel (python/, hatchling pinned in its pyproject.toml) into
# $WORK/wheel, with the notebook bundle inside (build_notebook_bundle first).
# pip runs from a venv of its own (a system python3 may have no pip module).
build_wheel() {
  ensure_python_venv
  local venv="$WORK/wheel-venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  rm -rf "$WORK/wheel"
  "$venv/bin/python" -m pip wheel --quiet --disable-pip-version-check --no-deps --wheel-dir "$WORK/wheel" ./python </dev/null
  ls -l "$WORK"/wheel/inloop_widgets-*.whl >&2
}

build_node_pkg() {
  ensure_rust_tools
  WASM_FEATURES=report-json,grade wasm_pack_release --target nodejs --out-dir "$WORK/pkg-node"
}

# ---------------------------------------------------------------- commands

cmd_build() {
  build_web
  build_notebook_bundle
  build_wheel
}

cmd_serve() {
  local port=8000 hosts=0
  while [ $# -gt 0 ]; do
    case "$1" in
      --hosts) hosts=1; shift ;;
      --port) port="${2:?--port needs a number}"; shift 2 ;;
      --port=*) port="${1#--port=}"; shift ;;
      *) die "serve: unknown argument '$1'" ;;
    esac
  done
  [[ "$port" =~ ^[0-9]+$ ]] || die "serve: port must be a number, got '$port'"
  ensure_node
  build_web
  if [ "$hosts" = 1 ]; then
    build_hosts
    say "serving the hosts at http://127.0.0.1:$port/ (plain/, book/, anywidget/; Ctrl-C stops)"
    exec node tools/serve.mjs --port "$port" "$WORK/hosts" </dev/null
  fi
  say "serving web/ at http://127.0.0.1:$port/ (Ctrl-C stops)"
  # tools/serve.mjs prints the URL once it listens (the browser tests use the same server).
  exec node tools/serve.mjs --port "$port" web </dev/null
}

# ---- bench: the engine beside its peers ---------------------------------------
# Native timings (bench/src/work.rs through inloop-bench's `work` bench, built for this CPU), perf profiles of
# the goal items, the same items as wasm32 under Node, the peers on the same data
# (bench/run.sh), the browser's timings (tests/browser/bench-run.mjs); then bench-report
# writes bench/results.json, prints the table and rewrites the README's "speed" block.
cmd_bench() {
  local quick=()
  while [ $# -gt 0 ]; do
    case "$1" in
      --quick) quick=(--quick); shift ;;
      *) die "bench: unknown argument '$1'" ;;
    esac
  done
  ensure_rust_tools
  ensure_node
  ensure_python_venv
  ensure_chromium
  command -v perf >/dev/null || { say "installing perf (linux-perf) for the profiles"; apt_install linux-perf || true; }
  # Ours as a user builds it: the default target (x86-64 baseline, SSE2), the kernels
  # dispatched at run time to the widest SIMD the CPU has (inloop-core's `std` feature).
  local out="$WORK/bench" native_target="$CARGO_TARGET_DIR"
  local native_build="release, the default target (no -C target-cpu), kernels dispatched at run time"
  mkdir -p "$out"
  rm -f "$out"/*.json "$out"/perf-*
  local loadavg_before
  loadavg_before="$(cut -d' ' -f1-3 /proc/loadavg)"

  say "bench: the engine natively ($native_build)"
  INLOOP_BENCH_JSON="$out/native.json" \
    cargo bench -p inloop-bench --bench work </dev/null
  local bin profiles=()
  bin="$(find "$native_target/release/deps" -maxdepth 1 -type f -executable -name 'work-*' -printf '%T@ %p\n' | sort -n | tail -1 | cut -d' ' -f2)"
  if command -v perf >/dev/null && [ -n "$bin" ]; then
    local id
    for id in ess_log ess_soft calibrate_beam kalman tempering_1000; do
      say "bench: perf profile of $id"
      if INLOOP_BENCH_ONLY="$id" perf record -q -e cpu-clock -o "$out/perf-$id.data" "$bin" --bench </dev/null >/dev/null 2>&1 &&
        perf report -i "$out/perf-$id.data" --no-children --stdio --sort symbol 2>/dev/null >"$out/perf-$id.txt"; then
        profiles+=(--profile "$id=$out/perf-$id.txt")
      fi
    done
  fi

  say "bench: the page's wasm modules (their sizes) and the same work as wasm32 under Node"
  build_web
  local entry module sizes=()
  for entry in "${WASM_MODULES[@]}"; do
    module="$(module_field "$entry" 1)"
    sizes+=(--size "web/$module=$(wc -c <"web/$module/inloop_wasm_bg.wasm"),$(gzip -9 -c "web/$module/inloop_wasm_bg.wasm" | wc -c),$(module_field "$entry" 4)")
  done
  WASM_CRATE=bench/wasm wasm_pack_release --target nodejs --out-dir "$out/pkg-bench"
  node bench/node.mjs "$out/pkg-bench" "$out/wasm.json" </dev/null

  say "bench: the peers (bench/run.sh)"
  bench/run.sh "${quick[@]}" --out "$out/peers.json"

  say "bench: the browser (headless Chromium)"
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error </dev/null &&
    CHROMIUM="$CHROMIUM" node bench-run.mjs "$out/browser.json" </dev/null)

  say "bench: the report"
  local page_build="opt-level z (core s; the lab s in web/pkg, z in the workers' modules), fat LTO, stripped"
  [ -n "$(wasm_rustflags)" ] && page_build+=", $(wasm_rustflags)"
  cargo run --quiet --release -p inloop-bench --bin bench-report -- \
    --native "$out/native.json" --wasm "$out/wasm.json" --peers "$out/peers.json" \
    --browser "$out/browser.json" "${profiles[@]}" "${sizes[@]}" \
    --native-build "$native_build" \
    --wasm-build "the page's release settings ($page_build), Node $(node --version)" \
    --page-build "$page_build" --loadavg-before "$loadavg_before" \
    --out bench/results.json --readme README.md </dev/null
}

# ---- weights: filled in by the trainer's engineer ---------------------------
cmd_weights() {
  cargo run --release -p inloop-train -- "$@"
}
# -----------------------------------------------------------------------------

# Test stages, in order, as "name:function": the runner, the result table, the check of
# --only and the usage text all read this one list. --only spells a name with dashes for
# its spaces ("cargo-test"). Each stage runs with no standard input; the first failure
# stops the run.
STAGE_LIST=(
  "fmt:stage_fmt"
  "clippy:stage_clippy"
  "doc:stage_doc"
  "cargo test:stage_cargo_test"
  "peers:stage_peers"
  "wasm test core:stage_wasm_test_core"
  "wasm test lab:stage_wasm_test_lab"
  "wasm test wasm:stage_wasm_test_wasm"
  "determinism:stage_determinism"
  "size:stage_size"
  "fuzz:stage_fuzz"
  "mdbook:stage_mdbook"
  "browser:stage_browser"
  "notebook:stage_notebook"
)
STAGES=()
RESULTS=()
FAILED=""

stage_name() { printf '%s' "${1%%:*}"; }
stage_fn() { printf '%s' "${1#*:}"; }
stage_key() {
  local name="${1%%:*}"
  printf '%s' "${name// /-}"
}
# The --only names of every stage, in order, separated by ", ".
stage_keys() {
  local entry keys=""
  for entry in "${STAGE_LIST[@]}"; do keys+="${keys:+, }$(stage_key "$entry")"; done
  printf '%s' "$keys"
}

stage_fmt() { cargo fmt --all --check; }
stage_clippy() { cargo clippy --workspace --all-targets --all-features -- -D warnings; }
# Every public item documented, every intra-doc link resolving, every doc example run by cargo test.
stage_doc() { RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps; }
stage_cargo_test() { cargo test --workspace --release; }

# The peer fixtures regenerated from the pinned peers (tests/peers/requirements.txt, a
# venv) on the engine's datasets, under the default CPU dispatch and under narrowed ones,
# diffed against the committed ones, and the engine held to them (tests/tests/peers.rs),
# each value within the bound its fixture states (tests/peers/bounds.py).
stage_peers() {
  ensure_python_venv
  tests/peers/run.sh
}

# wasm-pack test, then insist that at least one test actually ran on wasm32.
wasm_pack_test() {
  local crate="$1" log="$WORK/wasm-test-$1.log"
  local status=0 n
  wasm-pack test --node "$crate" 2>&1 | tee "$log" || status=$?
  n=$({ grep -Eo 'test result: ok\. [0-9]+ passed' "$log" || true; } | awk '{s += $4} END {print s + 0}')
  if grep -Eq 'test result: FAILED' "$log"; then
    echo "wasm-pack test --node $crate: a test failed" >&2
    return 1
  fi
  if [ "$status" != 0 ]; then
    echo "wasm-pack test --node $crate: failed with exit status $status" >&2
    return 1
  fi
  if [ "$n" -eq 0 ]; then
    echo "wasm-pack test --node $crate: no test executed on wasm32" >&2
    return 1
  fi
  echo "wasm-pack test --node $crate: $n tests passed on wasm32"
}
stage_wasm_test_core() { wasm_pack_test core; }
stage_wasm_test_lab() { wasm_pack_test lab; }
stage_wasm_test_wasm() { wasm_pack_test wasm; }

# The clinic computed natively and in wasm32 must agree byte for byte.
stage_determinism() {
  cargo run --release -p inloop-lab --example clinic -- --json >"$WORK/clinic-native.json"
  build_node_pkg
  node tests/browser/clinic_node.cjs "$WORK/pkg-node" >"$WORK/clinic-wasm.json"
  [ -s "$WORK/clinic-native.json" ] || { echo "native clinic wrote nothing" >&2; return 1; }
  if cmp -s "$WORK/clinic-native.json" "$WORK/clinic-wasm.json"; then
    echo "native and wasm32 clinic JSON identical ($(wc -c <"$WORK/clinic-native.json") bytes)"
  else
    echo "native and wasm32 clinic JSON differ:" >&2
    diff <(tr ',' '\n' <"$WORK/clinic-native.json") <(tr ',' '\n' <"$WORK/clinic-wasm.json") | head -40 >&2 || true
    return 1
  fi
  # The grade of tests/data: the example's files against the same grade run as wasm32, under
  # Chapter 10's score and under nav2's.
  grade_native
  node tests/browser/grade_node.cjs "$WORK/pkg-node" tests/data "$WORK/grade-wasm"
  same_files "$WORK/grade-native" "$WORK/grade-wasm" "grade" \
    report.json report.md amcl_calibrated.yaml model.json || return 1
  same_files "$WORK/grade-native-nav2" "$WORK/grade-wasm-nav2" "grade under nav2's score" \
    report.json report.md amcl_calibrated.yaml readings.csv || return 1
  echo "native and wasm32 grade files identical ($(wc -c <"$WORK/grade-native/report.json") bytes of report.json; under nav2's score $(wc -c <"$WORK/grade-native-nav2/readings.csv") bytes of readings.csv)"
}

# same_files NATIVE WASM WHAT FILE...: each FILE identical in both directories, else the
# first difference shown and a failure.
same_files() {
  local native="$1" wasm="$2" what="$3" f
  shift 3
  for f in "$@"; do
    if ! cmp -s "$native/$f" "$wasm/$f"; then
      echo "native and wasm32 $what differ in $f:" >&2
      diff "$native/$f" "$wasm/$f" | head -20 >&2 || true
      return 1
    fi
  done
}

# The native grades of tests/data (the files the browser test drops): the clinic sensor's
# scan log into $WORK/grade-native (Chapter 10's score) and $WORK/grade-native-nav2 (nav2's,
# the page's default for an AMCL file), the LiDAR's pair file into $WORK/grade-native-pairs.
grade_native() {
  cargo run --release -p inloop-lab --example grade -- --quiet --out "$WORK/grade-native" \
    --map tests/data/apartment.yaml --scans tests/data/scans_clinic.csv \
    --model tests/data/amcl_hand_tuned.yaml --score chapter10 >/dev/null
  cargo run --release -p inloop-lab --example grade -- --quiet --out "$WORK/grade-native-nav2" \
    --map tests/data/apartment.yaml --scans tests/data/scans_clinic.csv \
    --model tests/data/amcl_hand_tuned.yaml --score nav2 >/dev/null
  cargo run --release -p inloop-lab --example grade -- --quiet --out "$WORK/grade-native-pairs" \
    --pairs tests/data/pairs_lidar.csv --model tests/data/amcl_hand_tuned.yaml >/dev/null
}

# Every wasm module of WASM_MODULES within its gzip budget, or a failure naming each one
# over it with its size and budget.
stage_size() {
  build_web
  wasm_sizes
}

# Every export of the three web builds under Node with hostile arguments (tests/fuzz/fuzz.mjs:
# seeded, 100,000 calls; 0 panics, 0 module deaths, every refusal naming its input, memory
# within its bound). Its native half is inloop-wasm's fuzz_tests, in the cargo test stage.
stage_fuzz() {
  ensure_node
  build_web
  node tests/fuzz/fuzz.mjs </dev/null
}

# The mdBook preprocessor (mdbook-inloop/, a workspace of its own, since its build embeds the
# wasm): formatted, linted, and tested, its unit tests and a fresh `mdbook init` book built
# by the pinned mdBook through it, rebuilt, and broken on purpose (tests/book.rs).
stage_mdbook() {
  ensure_mdbook
  build_web
  local manifest=(--manifest-path mdbook-inloop/Cargo.toml)
  cargo fmt "${manifest[@]}" --check
  cargo clippy "${manifest[@]}" --locked --all-targets -- -D warnings
  MDBOOK="$(command -v mdbook)" cargo test "${manifest[@]}" --locked --release
  # Without web/'s build the crate's build must stop, naming what is missing.
  local out
  if out=$(INLOOP_WEB_DIR="$WORK/no-web-build" cargo check "${manifest[@]}" --locked 2>&1); then
    echo "mdbook-inloop built without the widgets' files" >&2
    return 1
  fi
  grep -q "the widgets' built files are missing" <<<"$out" || { echo "$out" >&2; return 1; }
  echo "without the wasm built, the preprocessor's build stops: $(grep -m1 -o "the widgets' built files are missing.*" <<<"$out")"
}

stage_browser() {
  ensure_node
  ensure_chromium
  build_web
  # Always fresh: the page is compared with what the engine computes now.
  cargo run --release -p inloop-lab --example clinic -- --json >"$WORK/clinic-native.json"
  grade_native
  # A million readings, for the streaming pass and the page's responsiveness.
  cargo run --release -p inloop-lab --example grade_data -- --large 125000 --out "$WORK" >/dev/null
  # The hosts the widgets are embedded in (hosts.test.mjs drives them).
  build_hosts
  cd tests/browser
  npm ci --no-audit --no-fund --loglevel=error </dev/null
  # node --test over tests/browser/*.test.mjs (package.json's "test" script).
  CHROMIUM="$CHROMIUM" CLINIC_JSON="$WORK/clinic-native.json" GRADE_NATIVE="$WORK/grade-native" \
    GRADE_LARGE="$WORK/scans_large.csv" HOSTS_ROOT="$WORK/hosts" PACKAGE_DIR="$ROOT/npm" BOOK_EXAMPLE="$ROOT/tests/hosts/book" \
    npm test --silent </dev/null
}

# The widgets in real notebook hosts (tests/notebook): a venv under $CARGO_TARGET_DIR with
# the pinned JupyterLab, anywidget and marimo (tests/notebook/requirements.txt) and the
# wheel built here; JupyterLab and marimo served on 127.0.0.1, driven by Playwright.
stage_notebook() {
  ensure_node
  ensure_chromium
  ensure_python_venv
  build_web
  build_notebook_bundle
  build_wheel
  local venv="$CARGO_TARGET_DIR/notebook-venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/notebook/requirements.txt </dev/null
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --force-reinstall --no-deps "$WORK"/wheel/inloop_widgets-*.whl </dev/null
  cd tests/notebook
  npm ci --no-audit --no-fund --loglevel=error </dev/null
  CHROMIUM="$CHROMIUM" NOTEBOOK_VENV="$venv" npm test --silent </dev/null
}

ONLY=""

# Dies unless every name in $ONLY is a stage's --only name.
check_only() {
  local want entry found
  local -a wanted
  IFS=, read -ra wanted <<<"$ONLY"
  [ "${#wanted[@]}" -gt 0 ] || die "test: --only needs stage names; the stages are: $(stage_keys)"
  for want in "${wanted[@]}"; do
    found=0
    for entry in "${STAGE_LIST[@]}"; do
      if [ "$(stage_key "$entry")" = "$want" ]; then found=1; fi
    done
    [ "$found" = 1 ] || die "test: --only: no stage is called '$want'; the stages are: $(stage_keys)"
  done
}

# Runs one stage and records its result; a failed stage's name goes to $FAILED.
# run_stage must not be called inside a conditional (`a && b`, `if`, `||`): bash ignores
# `set -e` in everything such a call runs, the stage's subshell included, and a stage
# would then only fail when its last command does.
run_stage() {
  local name="$1" fn="$2" start end rc
  STAGES+=("$name")
  if [ -n "$ONLY" ] && [[ ",$ONLY," != *",${name// /-},"* ]]; then
    RESULTS+=("skipped (--only)")
    return 0
  fi
  say "stage: $name"
  start=$(date +%s)
  set +e
  (set -e; "$fn") </dev/null
  rc=$?
  set -e
  end=$(date +%s)
  if [ "$rc" = 0 ]; then
    RESULTS+=("passed $((end - start))s")
  else
    RESULTS+=("FAILED $((end - start))s")
    FAILED="$name"
  fi
}

print_table() {
  local passed=0 failed=0 i
  printf '\n%-18s %s\n' "stage" "result"
  printf '%-18s %s\n' "-----" "------"
  for i in "${!STAGE_LIST[@]}"; do
    if [ "$i" -lt "${#RESULTS[@]}" ]; then
      printf '%-18s %s\n' "$(stage_name "${STAGE_LIST[$i]}")" "${RESULTS[$i]}"
      case "${RESULTS[$i]}" in
        passed*) passed=$((passed + 1)) ;;
        skipped*) ;;
        *) failed=$((failed + 1)) ;;
      esac
    else
      printf '%-18s %s\n' "$(stage_name "${STAGE_LIST[$i]}")" "not run"
    fi
  done
  echo
  echo "$passed passed, $failed failed"
}

cmd_test() {
  while [ $# -gt 0 ]; do
    case "$1" in
      --only) ONLY="${2:?--only needs stage names}"; shift 2 ;;
      --only=*) ONLY="${1#--only=}"; [ -n "$ONLY" ] || die "test: --only needs stage names"; shift ;;
      *) die "test: unknown argument '$1'" ;;
    esac
  done
  [ -z "$ONLY" ] || check_only
  export CI="${CI:-true}"
  # One id per run: the stages that need the wasm modules build them once (build_web).
  export INLOOP_RUN="$$.$(date +%s)"
  ensure_rust_tools
  ensure_node
  local entry
  for entry in "${STAGE_LIST[@]}"; do
    run_stage "$(stage_name "$entry")" "$(stage_fn "$entry")"
    [ -z "$FAILED" ] || break
  done
  print_table
  if [ -n "$FAILED" ]; then
    echo "build.sh test: stage '$FAILED' failed (see its output above)" >&2
    exit 1
  fi
}

# The header comment above, then the stages.
usage() {
  awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$0"
  echo
  echo "Stages, in order (names for --only): $(stage_keys)"
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  serve) cmd_serve "$@" ;;
  build) cmd_build "$@" ;;
  weights) cmd_weights "$@" ;;
  bench) cmd_bench "$@" ;;
  test) cmd_test "$@" ;;
  -h | --help | help) usage ;;
  *) usage >&2; exit 2 ;;
esac
