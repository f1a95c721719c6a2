"""Work spread over processes with results in input order, so `--jobs` never changes results."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any


def ordered_map(
    work: Callable, items: list, jobs: int, init: Callable, initargs: tuple, chunksize: int = 1
) -> Iterator[Any]:
    """`work(item)` for each item, in order: in this process for one job, else in `jobs` forked
    processes, each set up once by `init(*initargs)`."""
    if jobs <= 1 or len(items) < 2:
        init(*initargs)
        yield from map(work, items)
        return
    import multiprocessing as mp

    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    with ctx.Pool(min(jobs, len(items)), initializer=init, initargs=initargs) as pool:
        yield from pool.imap(work, items, chunksize=chunksize)
