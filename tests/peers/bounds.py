"""The bound each peer value is held to, derived from how it is computed.

A bound is {"at": [...], "rel": r, "abs": a, "why": text}: two values x, y of the quantity
agree when |x - y| <= max(r * max(|x|, |y|), a). "at" lists the places in the fixture's
"reference" that hold the quantity (a path with [*] for any index, e.g.
"cases[*].rows[*].loglike[*]"); an empty list marks a bound used for a derived comparison
only (the Rust test's sums and identities). Every number in a fixture's "reference" must be
covered by exactly one bound (compare.py checks), so every value carries its bound.

The same bound serves both comparisons the stage makes:
  - a regenerated fixture against the committed one (another CPU's numpy and OpenBLAS pick
    other kernels: only rounding moves, never the method), and
  - the engine against the peer (tests/tests/peers.rs).
Each bound is the size of the difference two correct implementations of the same method
may show: twice the error bound of one (Higham, "Accuracy and Stability of Numerical
Algorithms", 2nd ed.: recursive summation, Section 4.2; products and quotients, Section 3.1),
plus the method's own truncation error where it has one (finite differences). Bounds are
rounded up to two significant digits so that the bound itself is stable across machines.
"""

import math

import numpy as np

EPS = float(np.finfo(float).eps)  # 2^-52, the spacing of doubles at 1
U = EPS / 2  # unit roundoff: one correctly rounded operation errs by at most U relative

# Operations a single term (a log-likelihood term, a density) costs, with margin: each
# contributes at most U relative, and libm's exp, log and erf are within a few ulp.
TERM_OPS = 16


def up(x):
    """x rounded up to two significant digits (0 stays 0)."""
    if x == 0.0:
        return 0.0
    if not math.isfinite(x) or x < 0:
        raise ValueError(f"a bound must be finite and non-negative, got {x!r}")
    e = math.floor(math.log10(x)) - 1
    m = math.ceil(x / 10.0**e - 1e-9)
    return float(f"{m}e{e}")


def bound(at, why, rel=0.0, abs_=0.0):
    """A bound entry; rel and abs_ are rounded up to two significant digits."""
    return {"at": list(at), "rel": up(rel), "abs": up(abs_), "why": why}


def exact(at, why):
    """A value that must match to the bit (integers, counts, flags, identities)."""
    return {"at": list(at), "rel": 0.0, "abs": 0.0, "why": why}


def recursive_depth(n):
    """How many additions a term goes through in a left-to-right sum of n terms."""
    return max(n - 1, 0)


def pairwise_depth(n):
    """The same for numpy's pairwise summation (np.sum, np.mean on contiguous float64):
    below 8 terms a plain loop, up to 128 eight interleaved accumulators of n/8 terms each
    then combined in 3 levels, above that halves summed recursively."""
    if n < 8:
        return recursive_depth(n)
    if n <= 128:
        return math.ceil(n / 8) + 3
    return 1 + pairwise_depth(n - (n // 2 - (n // 2) % 8))


def summation_error(n, magnitude_sum, depth=recursive_depth):
    """Error bound of one sum of n terms, each itself a few operations: depth(n) U sum |x_i|
    for the additions (Higham 4.2: recursive summation n - 1, pairwise about log2 n) plus
    TERM_OPS U sum |x_i| for the terms."""
    return (depth(n) + TERM_OPS) * U * magnitude_sum


def agree(x, y, b):
    """Whether x and y agree under bound b (see the module doc)."""
    d = abs(x - y)
    return d <= max(b["rel"] * max(abs(x), abs(y)), b["abs"])


def glob_match(pattern, path):
    """Whether a reference path ("cases[1].rows[0].loglike") matches a pattern with [*]."""
    p, q = pattern.split("["), path.split("[")
    if len(p) != len(q):
        return False
    for a, b in zip(p, q):
        if a.startswith("*]"):
            if "]" not in b or not b.split("]", 1)[0].isdigit() or a[2:] != b.split("]", 1)[1]:
                return False
        elif a != b:
            return False
    return True


def bound_for(tolerance, path):
    """The (name, bound) of the one entry of a fixture's tolerance covering `path`; raises
    if none or several do."""
    hits = [(name, b) for name, b in tolerance.items() if any(glob_match(a, path) for a in b["at"])]
    if len(hits) != 1:
        what = "no bound" if not hits else "several bounds (" + ", ".join(n for n, _ in hits) + ")"
        raise KeyError(f"reference value {path}: {what} in the fixture's tolerance")
    return hits[0]
