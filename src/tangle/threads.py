"""Run a numba kernel over index ranges on several threads (the kernels release the GIL).

numba's ``prange`` cannot pass nested argument bundles (NamedTuples of NamedTuples) to its
threads, so the query-level loops (poses, replicates, drag directions) split their index range into
one contiguous chunk per thread instead. Each index is computed independently, so results do not
depend on the number of threads.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numba


def run_chunks(kernel, n: int, *args, threads: int | None = None) -> None:
    """Call ``kernel(lo, hi, *args)`` on contiguous chunks covering ``range(n)``, one per thread.

    Parameters
    ----------
    kernel : numba dispatcher compiled with ``nogil=True``
        Writes its results for indices lo..hi-1 into output arrays among ``args``.
    n : int
        Number of indices.
    threads : int, optional
        Default: ``numba.get_num_threads()``.
    """
    k = max(1, min(int(n), numba.get_num_threads() if threads is None else int(threads)))
    if k == 1:
        kernel(0, int(n), *args)
        return
    bounds = [round(i * n / k) for i in range(k + 1)]
    with ThreadPoolExecutor(k) as pool:
        futures = [pool.submit(kernel, bounds[i], bounds[i + 1], *args) for i in range(k)]
        for f in futures:
            f.result()
