"""Test-session settings.

parakin parallelises over batches itself; multi-threaded BLAS inside the many small SVDs
of the tests only contends with it (20-50x slower rigidity ranks measured on 2 loaded
cores). One BLAS thread, set before numpy is first imported.
"""

import os
import sys

if "numpy" not in sys.modules:  # too late otherwise: OpenBLAS reads it when it loads
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
