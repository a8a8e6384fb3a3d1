"""Prints the kernels this process's numpy and OpenBLAS dispatch to, in one line each:
numpy's SIMD baseline, the dispatch targets it found and those it did not (as
numpy.show_runtime() reports them, after NPY_DISABLE_CPU_FEATURES), and each BLAS library's
core type (after OPENBLAS_CORETYPE), so a peer stage's output says what machine it emulated."""

import numpy as np
import scipy.linalg  # noqa: F401  (loads scipy's own OpenBLAS, listed below)
from numpy.core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
from threadpoolctl import threadpool_info

found = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
missing = [f for f in __cpu_dispatch__ if not __cpu_features__.get(f)]
print(f"    numpy {np.__version__}: baseline {' '.join(__cpu_baseline__)}; found {' '.join(found) or '-'}; "
      f"not found {' '.join(missing) or '-'}")
for lib in threadpool_info():
    if lib.get("internal_api") == "openblas":
        name = lib["filepath"].split("/site-packages/")[-1]
        print(f"    OpenBLAS {lib.get('version')} core {lib.get('architecture')} ({name})")
