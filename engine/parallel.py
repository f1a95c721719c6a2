"""Work spread over processes with results in input order, so `--jobs` never changes results.

Workers ignore Ctrl-C (a terminal sends it to the whole group): the parent alone decides, and on
Ctrl-C or SIGTERM it kills the workers (no tracebacks, no process left behind) and re-raises as
KeyboardInterrupt. The processes are a `concurrent.futures.ProcessPoolExecutor`'s: a worker that
dies abruptly (a SIGTERM to the whole group, the out-of-memory killer) marks it broken instead of
leaving a queue lock held, on which `multiprocessing.Pool.terminate` waited for ever (one
interrupted batch in about 25 hung so)."""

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
    from concurrent.futures import ProcessPoolExecutor

    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    pool = ProcessPoolExecutor(
        min(jobs, len(items)), mp_context=ctx, initializer=_worker_init, initargs=(init, initargs)
    )
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        # submitted here, not by `pool.map`: its iterator cancels what is left when it is
        # interrupted, and on 3.11 a broken pool's manager then fails on the cancelled futures
        # (a traceback from its thread)
        chunks = [
            pool.submit(_run_chunk, work, items[i : i + chunksize])
            for i in range(0, len(items), chunksize)
        ]
        for chunk in chunks:
            yield from chunk.result()
    except BaseException:
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            proc.kill()  # the workers, at once
        raise
    finally:
        pool.shutdown(wait=True)
        signal.signal(signal.SIGTERM, previous)


def _run_chunk(work: Callable, chunk: list) -> list:
    return [work(item) for item in chunk]
