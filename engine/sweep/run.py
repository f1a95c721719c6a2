"""Playing a sweep on Dask: every (cell, game) a task, on a local cluster villa starts itself or
on a running scheduler; each game's record appended to a JSON-lines stream as it arrives, so an
interrupted sweep resumes where it stopped. Workers receive each cell's resolved files once
(scattered) and load a config once per content hash."""

from __future__ import annotations

import json
import logging
import os
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..files import WriteError
from .spec import Cell, Sweep

_CONFIGS: dict[str, Any] = {}  # on a worker: content hash -> TeamConfig


@dataclass(frozen=True)
class Bundle:
    """A resolved config as it travels to workers: its files and their content hash."""

    hash: str
    files: dict[str, Any]


def config_for(bundle: Bundle):
    """The bundle's config, loaded once per worker process and hash."""
    if bundle.hash not in _CONFIGS:
        from ..config.bundles import unpack_files

        work = tempfile.mkdtemp(prefix=f"villa-{bundle.hash[:12]}-")
        _CONFIGS[bundle.hash] = unpack_files(bundle.files, Path(work), f"bundle {bundle.hash}")
    return _CONFIGS[bundle.hash]


def play_task(
    cell: str,
    us: Bundle,
    them: Bundle,
    index: int,
    seed: int,
    minutes: float | None,
    formation: str | None,
    them_formation: str | None,
) -> dict:
    """One game of one cell, as its stream record."""
    from ..sim.batch import play_game

    r = play_game(config_for(us), config_for(them), index, seed, minutes, formation, them_formation)
    return {
        "type": "game",
        "cell": cell,
        "hash": us.hash,
        "index": index,
        "seed": seed,
        "us_home": r.us_home,
        "us": r.us,
        "them": r.them,
    }


class StreamMismatch(Exception):
    """The stream file holds results of another sweep."""


class ClusterUnreachable(Exception):
    """No Dask scheduler answers at the address given."""


def read_stream(path: Path, identity: dict) -> tuple[list[dict], int]:
    """The game records already in the stream at `path` (none if it is missing or empty) and
    the length in bytes of its complete lines, after checking that it belongs to this sweep.
    A torn last line (a write cut off by an interruption) is not counted."""
    if not path.exists() or path.stat().st_size == 0:
        return [], 0
    data = path.read_bytes()
    complete = data[: data.rfind(b"\n") + 1]
    records = []
    for k, line in enumerate(complete.decode("utf-8", "replace").splitlines()):
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            raise StreamMismatch(f"{path}:{k + 1}: not a line of a villa sweep stream") from None
        if k == 0 and (
            not isinstance(rec, dict)
            or rec.get("type") != "sweep"
            or rec.get("identity") != identity
        ):
            raise StreamMismatch(
                f"{path} holds results of another sweep (its cells, seed, length or opponent "
                "differ); give another --out, or delete the file to start again"
            )
        if isinstance(rec, dict) and rec.get("type") == "game":
            records.append(rec)
    if not complete:
        raise StreamMismatch(f"{path} is not a villa sweep stream; give another --out")
    return records, len(complete)


def _open_stream(path: Path, identity: dict, valid: int):
    """The stream opened for appending, its header written first when new."""
    try:
        if valid == 0:
            path.parent.mkdir(parents=True, exist_ok=True)
            f = path.open("w", encoding="utf-8")
            f.write(json.dumps({"type": "sweep", "identity": identity}) + "\n")
            f.flush()
            return f
        with path.open("r+b") as g:  # drop a torn last line before appending
            g.truncate(valid)
        return path.open("a", encoding="utf-8")
    except OSError as exc:
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from None


def _client(cluster: str | None, workers: int):
    import dask
    from dask.distributed import Client, LocalCluster

    if cluster:
        try:
            return Client(cluster, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise ClusterUnreachable(
                f"cannot reach the Dask scheduler at {cluster} ({exc.__class__.__name__}); start "
                "one with `dask scheduler` and workers with `dask worker ADDR`"
            ) from None
        except ValueError as exc:  # not an address at all
            raise ClusterUnreachable(
                f"--cluster {cluster!r} is not a scheduler address ({exc}); give one such as "
                "tcp://10.0.0.5:8786"
            ) from None
    # measured on games of 2 x 1 min: the nanny's MALLOC_TRIM_THRESHOLD_=65536 costs a game loop
    # about 15% more CPU (1.10 s against 0.91 s), the worker's sampling profiler (a stack walk
    # every 10 ms) about 5% more; without both a game costs what it costs in this process
    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    dask.config.set(
        {"distributed.nanny.pre-spawn-environ": env, "distributed.worker.profile.enabled": False}
    )
    local = LocalCluster(
        n_workers=workers,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        # a worker whose heartbeat outlives the scheduler at shutdown logs a traceback at ERROR;
        # a game's own failure reaches the client as its future's exception all the same
        silence_logs=logging.CRITICAL,
    )
    return Client(local), local


@dataclass(frozen=True)
class Games:
    """What every game of a sweep or a tune shares: the opponent, seeds and length."""

    opponent: Cell
    seed: int
    minutes: float | None
    formation: str | None
    them_formation: str | None


class Stream:
    """A JSON-lines stream of game records under an identity header: existing records read
    (after checking the identity), new ones appended and synced one by one."""

    def __init__(self, path: Path, identity: dict):
        self.path, self.identity = path, identity
        self.records, self._valid = read_stream(path, identity)
        self._f: Any = None

    def append(self, rec: dict) -> None:
        if self._f is None:
            self._f = _open_stream(self.path, self.identity, self._valid)
        f = self._f
        f.write(json.dumps(rec) + "\n")
        f.flush()
        os.fsync(f.fileno())
        self.records.append(rec)

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None


@contextmanager
def dask_client(cluster: str | None, workers: int) -> Iterator[Any]:
    """A client of the scheduler at `cluster`, or of a local cluster of `workers` processes
    started (and stopped) here."""
    client, local = _client(cluster, workers)
    try:
        yield client
    finally:
        client.close()
        if local is not None:
            local.close()


def play_on(client, games: Games, todo: list[tuple[Cell, int, dict]]) -> Iterator[dict]:
    """Play game `index` of each (cell, index, extra fields) on the cluster; records (with the
    extra fields) in the order they finish."""
    from dask.distributed import as_completed

    from ..sim.batch import game_seed

    if not todo:
        return
    them = client.scatter(Bundle(games.opponent.hash, games.opponent.files), broadcast=True)
    scattered = {}
    for c, _, _ in todo:
        if c.name not in scattered:
            scattered[c.name] = client.scatter(Bundle(c.hash, c.files), broadcast=True)
    futures = {
        client.submit(
            play_task,
            c.name,
            scattered[c.name],
            them,
            i,
            game_seed(games.seed, i),
            games.minutes,
            games.formation,
            games.them_formation,
            pure=False,
        ): extra
        for c, i, extra in todo
    }
    for fut in as_completed(list(futures)):
        yield {**fut.result(), **futures[fut]}


def run_sweep(
    sweep: Sweep,
    out: Path,
    games: int,
    cluster: str | None = None,
    workers: int = 2,
    on_record: Callable[[dict], None] | None = None,
) -> list[dict]:
    """Play every game of every cell not yet in the stream at `out`; returns all records of
    this sweep's first `games` games per cell, in cell and game order."""
    from ..sim.batch import game_seed

    stream = Stream(out, sweep.identity())
    have = {(r["cell"], r["index"]) for r in stream.records}
    todo: list[tuple[Cell, int, dict]] = [
        (c, i, {}) for c in sweep.cells for i in range(games) if (c.name, i) not in have
    ]
    s = sweep.spec
    shared = Games(sweep.opponent, s.seed, s.minutes, s.formation, s.opponent.formation)
    try:
        if todo:
            with dask_client(cluster, workers) as client:
                for rec in play_on(client, shared, todo):
                    stream.append(rec)
                    if on_record is not None:
                        on_record(rec)
    finally:
        stream.close()
    order = {c.name: k for k, c in enumerate(sweep.cells)}
    wanted = [r for r in stream.records if r["cell"] in order and r["index"] < games]
    assert all(r["seed"] == game_seed(s.seed, r["index"]) for r in wanted)
    return sorted(wanted, key=lambda r: (order[r["cell"]], r["index"]))
