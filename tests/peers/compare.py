"""Diffs freshly generated peer fixtures against the committed ones.

    python tests/peers/compare.py NEW_DIR COMMITTED_DIR

A fixture is stale when its inputs (the engine's datasets) or its metadata (formats, peer
versions, conventions, tolerances) differ at all, or when a peer's reference value moved by
more than 1e-12 relative (1e-300 absolute near 0): the pinned peers are deterministic, and
that margin only absorbs last-bit differences of numpy's SIMD kernels between CPUs. Exits 1
on any difference, with the worst few listed; prints the worst reference drift per fixture.
"""

import json
import math
import os
import sys

REL = 1e-12


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def walk(new, old, path, in_reference, out):
    """Appends (path, kind, detail, drift) for every difference; returns the worst drift."""
    if is_number(new) and is_number(old):
        a, b = float(new), float(old)
        if a == b:
            return 0.0
        if not in_reference:
            out.append((path, "input", f"{old!r} -> {new!r}", math.inf))
            return math.inf
        drift = abs(a - b) / max(abs(a), abs(b))
        if drift > REL and abs(a - b) > 1e-300:
            out.append((path, "drift", f"{old!r} -> {new!r}", drift))
        return drift
    if type(new) is not type(old):
        out.append((path, "type", f"{type(old).__name__} -> {type(new).__name__}", math.inf))
        return math.inf
    if isinstance(new, dict):
        worst = 0.0
        for k in sorted(set(new) | set(old)):
            if k not in new or k not in old:
                out.append((f"{path}.{k}", "key", "added" if k in new else "removed", math.inf))
                worst = math.inf
            else:
                worst = max(worst, walk(new[k], old[k], f"{path}.{k}", in_reference or k == "reference", out))
        return worst
    if isinstance(new, list):
        if len(new) != len(old):
            out.append((path, "length", f"{len(old)} -> {len(new)}", math.inf))
            return math.inf
        worst = 0.0
        for i, (a, b) in enumerate(zip(new, old)):
            worst = max(worst, walk(a, b, f"{path}[{i}]", in_reference, out))
        return worst
    if new != old:
        out.append((path, "value", f"{old!r} -> {new!r}", math.inf))
        return math.inf
    return 0.0


def main():
    new_dir, old_dir = sys.argv[1], sys.argv[2]
    new_files = sorted(f for f in os.listdir(new_dir) if f.endswith(".json"))
    old_files = sorted(f for f in os.listdir(old_dir) if f.endswith(".json"))
    bad = False
    for f in sorted(set(new_files) ^ set(old_files)):
        print(f"{f}: {'not committed' if f in new_files else 'committed but no longer generated'}")
        bad = True
    for f in sorted(set(new_files) & set(old_files)):
        with open(os.path.join(new_dir, f)) as a, open(os.path.join(old_dir, f)) as b:
            new, old = json.load(a), json.load(b)
        out = []
        worst = walk(new, old, "", False, out)
        if out:
            bad = True
            print(f"{f}: STALE, {len(out)} differences")
            for path, kind, detail, _ in sorted(out, key=lambda t: -t[3])[:8]:
                print(f"    {kind:<8} {path}: {detail}")
        else:
            print(f"{f}: up to date (worst reference drift {worst:.1e}, limit {REL:.0e})")
    if bad:
        print("peer fixtures are stale: run tests/peers/run.sh --update and review the diff")
        sys.exit(1)


if __name__ == "__main__":
    main()
