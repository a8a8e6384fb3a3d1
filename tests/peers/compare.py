"""Diffs freshly generated peer fixtures against the committed ones.

    python tests/peers/compare.py NEW_DIR COMMITTED_DIR [--label TEXT]
    python tests/peers/compare.py --self-test COMMITTED_DIR

A fixture is stale when its inputs (the engine's datasets) or its metadata (formats, peer
versions, conventions) differ at all, when a bound's place or reason changed or its size
moved by more than a factor of 2 (a bound is a scale estimate), or when a reference value
moved by more than the bound the committed fixture states for it (bounds.py): another
CPU's numpy and OpenBLAS pick other kernels, which moves last bits, never the method.
Every reference value must be covered by exactly one bound. Exits 1 on any difference,
naming the value, its bound and the bound's reason; prints, per fixture, the value that
came closest to its bound.
"""

import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bounds import agree, bound_for  # noqa: E402


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def leaves(x, path=""):
    """(path, value) for every leaf below x, paths as bounds.py spells them."""
    if isinstance(x, dict):
        for k in x:
            yield from leaves(x[k], f"{path}.{k}" if path else k)
    elif isinstance(x, list):
        for i, v in enumerate(x):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, x


def shape(x):
    """The structure of x with its leaves' types: what must not change at all."""
    if isinstance(x, dict):
        return {k: shape(v) for k, v in x.items()}
    if isinstance(x, list):
        return [shape(v) for v in x]
    return "number" if is_number(x) else type(x).__name__


def compare_tolerance(new, old, out):
    for name in sorted(set(new) | set(old)):
        if name not in new or name not in old:
            out.append(f"bound '{name}': {'added' if name in new else 'removed'}")
            continue
        a, b = new[name], old[name]
        if a["at"] != b["at"] or a["why"] != b["why"]:
            out.append(f"bound '{name}': its places or its reason changed")
        for k in ("rel", "abs"):
            x, y = float(a[k]), float(b[k])
            if (x == 0.0) != (y == 0.0) or (x > 0.0 and not 0.5 <= x / y <= 2.0):
                out.append(f"bound '{name}': {k} {y!r} -> {x!r} (more than a factor of 2)")


def compare_fixture(new, old):
    """(differences, closest): every difference as text, and the value nearest its bound."""
    out = []
    for key in sorted(set(new) | set(old)):
        if key not in new or key not in old:
            out.append(f"section '{key}': {'added' if key in new else 'removed'}")
        elif key == "tolerance":
            compare_tolerance(new[key], old[key], out)
        elif key != "reference" and new[key] != old[key]:
            out.append(f"section '{key}' changed (inputs or metadata: not a CPU's rounding)")
    if out:
        return out, None
    if shape(new["reference"]) != shape(old["reference"]):
        return ["the reference's structure changed (keys, lengths or types)"], None
    tolerance = old["tolerance"]
    closest = (0.0, "-", "-")
    for (path, a), (_, b) in zip(leaves(new["reference"]), leaves(old["reference"])):
        try:
            name, bnd = bound_for(tolerance, path)
        except KeyError as e:
            out.append(str(e.args[0]))
            continue
        if not is_number(a):
            if a != b:
                out.append(f"{path}: {b!r} -> {a!r} (bound '{name}': exact)")
            continue
        if not agree(float(a), float(b), bnd):
            out.append(f"{path}: {b!r} -> {a!r}, outside bound '{name}' (rel {bnd['rel']:.1e}, abs "
                       f"{bnd['abs']:.1e}): {bnd['why']}")
            continue
        d = abs(float(a) - float(b))
        if d > 0.0:
            allowed = max(bnd["rel"] * max(abs(a), abs(b)), bnd["abs"])
            if d / allowed > closest[0]:
                closest = (d / allowed, path, name)
    return out, closest


def set_leaf(x, path, value):
    """x with the leaf at `path` (as leaves() spells it) replaced by value, in place."""
    parts = path.replace("[", ".[").split(".")
    for i, p in enumerate(parts):
        key = int(p[1:-1]) if p.startswith("[") else p
        if i == len(parts) - 1:
            x[key] = value
        else:
            x = x[key]


def self_test(fixture_dir):
    """For every bound of every committed fixture, its first numeric value moved by 3 times
    what the bound allows (an exact one by 1) must be refused, and one moved by half of it
    accepted: the comparison can fail, and fails where the bounds say."""
    import copy

    refused = accepted = 0
    for f in sorted(os.listdir(fixture_dir)):
        if not f.endswith(".json"):
            continue
        with open(os.path.join(fixture_dir, f)) as fh:
            old = json.load(fh)
        seen = set()
        for path, value in leaves(old["reference"]):
            if not is_number(value):
                continue
            name, bnd = bound_for(old["tolerance"], path)
            if name in seen:
                continue
            seen.add(name)
            allowed = max(bnd["rel"] * abs(value), bnd["abs"])
            for factor, should_pass in ((3.0, False), (0.5, True)):
                if allowed == 0.0 and should_pass:
                    continue
                new = copy.deepcopy(old)
                moved = value + (factor * allowed if allowed > 0.0 else 1)
                set_leaf(new["reference"], path, moved)
                out, _ = compare_fixture(new, old)
                if bool(out) == should_pass:
                    sys.exit(f"compare.py self-test: {f} {path} moved by {factor} x its bound '{name}' was "
                             f"{'refused' if out else 'accepted'}")
                refused += not should_pass
                accepted += should_pass
    print(f"compare.py self-test: {refused} values moved past their bounds refused, {accepted} moved within "
          f"them accepted")


def main():
    args = sys.argv[1:]
    if args[:1] == ["--self-test"]:
        self_test(args[1])
        return
    label = "default"
    if "--label" in args:
        i = args.index("--label")
        label = args[i + 1]
        del args[i : i + 2]
    new_dir, old_dir = args
    new_files = sorted(f for f in os.listdir(new_dir) if f.endswith(".json"))
    old_files = sorted(f for f in os.listdir(old_dir) if f.endswith(".json"))
    bad = False
    for f in sorted(set(new_files) ^ set(old_files)):
        print(f"{f}: {'not committed' if f in new_files else 'committed but no longer generated'}")
        bad = True
    for f in sorted(set(new_files) & set(old_files)):
        with open(os.path.join(new_dir, f)) as a, open(os.path.join(old_dir, f)) as b:
            new, old = json.load(a), json.load(b)
        out, closest = compare_fixture(new, old)
        if out:
            bad = True
            print(f"{f} [{label}]: STALE, {len(out)} differences")
            for line in out[:8]:
                print(f"    {line}")
        else:
            ratio, path, name = closest
            moved = f"closest to its bound: {path} at {ratio:.1e} of '{name}'" if ratio > 0 else "no value moved"
            print(f"{f} [{label}]: up to date ({moved})")
    if bad:
        print("peer fixtures are stale: a value moved past its bound, or inputs, metadata or bounds changed; "
              "run tests/peers/run.sh --update and review the diff")
        sys.exit(1)


if __name__ == "__main__":
    main()
