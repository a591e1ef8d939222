"""Work on several threads of one job, for code that releases the GIL (numba kernels compiled
``nogil``, scipy.ndimage filters); a job's thread count is ``numba.get_num_threads()``, which
:func:`tangle.script.job` sets to the rule's threads.

numba's ``prange`` cannot pass nested argument bundles (NamedTuples of NamedTuples) to its
threads, so the query-level loops (poses, replicates, drag directions) split their index range into
one contiguous chunk per thread instead (:func:`run_chunks`); the blockwise SEM stages map a
function over blocks (:func:`map_in_threads`). Each index or item is computed independently, so
results do not depend on the number of threads.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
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


def map_in_threads(fn: Callable, items: Iterable, threads: int | None = None) -> Iterator:
    """``map(fn, items)`` on ``threads`` threads (default ``numba.get_num_threads()``), results in
    the order of ``items``; at most ``threads`` items are worked on at once, so memory grows
    with the threads, not with the items. One thread: the plain ``map``, in this thread."""
    k = max(1, numba.get_num_threads() if threads is None else int(threads))
    if k == 1:
        yield from map(fn, items)
        return
    with ThreadPoolExecutor(k) as pool:
        pending = []
        for item in items:
            pending.append(pool.submit(fn, item))
            if len(pending) >= k:
                yield pending.pop(0).result()
        for future in pending:
            yield future.result()
