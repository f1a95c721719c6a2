"""Work spread over processes with results in input order, so `--jobs` never changes results.

Workers ignore Ctrl-C (a terminal sends it to the whole group): the parent alone decides, and on
Ctrl-C or SIGTERM it terminates the workers (SIGTERM kills a worker silently: no tracebacks, no
process left behind) and re-raises as KeyboardInterrupt."""

from __future__ import annotations

import signal
from collections.abc import Callable, Generator
from typing import Any


def _worker_init(init: Callable, initargs: tuple) -> None:
    # a terminal's Ctrl-C reaches the workers too: only the parent acts on it
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # `terminate` ends a worker at once, silently
    init(*initargs)


def _terminate(signum, frame) -> None:  # SIGTERM in the parent: end like Ctrl-C
    raise KeyboardInterrupt


def ordered_map(
    work: Callable, items: list, jobs: int, init: Callable, initargs: tuple, chunksize: int = 1
) -> Generator[Any, None, None]:
    """`work(item)` for each item, in order: in this process for one job, else in `jobs` forked
    processes, each set up once by `init(*initargs)`."""
    if jobs <= 1 or len(items) < 2:
        init(*initargs)
        yield from map(work, items)
        return
    import multiprocessing as mp

    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    pool = ctx.Pool(min(jobs, len(items)), initializer=_worker_init, initargs=(init, initargs))
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        yield from pool.imap(work, items, chunksize=chunksize)
        pool.close()
    except BaseException:
        # not SIGKILL first: a worker killed while it holds the pool's queue lock would make
        # `terminate` wait for ever; `terminate` lets idle workers drop the lock, then ends all
        pool.terminate()
        raise
    finally:
        pool.join()
        signal.signal(signal.SIGTERM, previous)
