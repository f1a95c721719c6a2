"""`villa run`, `villa gc listen`, `villa gc send`."""

from __future__ import annotations

import ipaddress
import json
import socket
import sys
import time
from pathlib import Path

import click

from villa_cli.main import (
    FiniteRange,
    cli,
    complete_formation,
    fail,
    fail_invalid,
    profile_of,
    root_of,
)

STATE_CHOICES = ["initial", "ready", "set", "playing", "finished"]


@cli.command("run")
@click.option(
    "--world",
    "world_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="World snapshot file, re-read whenever it changes.",
)
@click.option(
    "--sim",
    "use_sim",
    is_flag=True,
    help="Take world snapshots from a simulated game instead (vs the baseline).",
)
@click.option(
    "--gc-port",
    type=click.IntRange(0, 65535),
    default=3838,
    show_default=True,
    help="GameController UDP port.",
)
@click.option(
    "--gc-bind",
    default="0.0.0.0",
    show_default=True,
    help="Address to listen on for GameController packets.",
)
@click.option("--no-gc", is_flag=True, help="Do not listen for GameController packets.")
@click.option(
    "--team-number",
    type=click.IntRange(0, 255),
    help="Our SPL team number in GameController packets (default: team.yaml's).",
)
@click.option(
    "--formation", shell_complete=complete_formation, help="Formation (default: the team's)."
)
@click.option(
    "--rate",
    type=FiniteRange(min=0.1, max=100),
    default=6.0,
    show_default=True,
    help="Decisions per second.",
)
@click.option("--ticks", type=click.IntRange(min=1), help="Stop after this many ticks.")
@click.option(
    "--out",
    "out_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Append JSON lines here instead of standard output.",
)
@click.pass_context
def run_cmd(
    ctx, world_file, use_sim, gc_port, gc_bind, no_gc, team_number, formation, rate, ticks, out_file
) -> None:
    """The decision loop: GameController + world snapshots -> one JSON line per decision.
    Follows the active profile (`villa config use`) without a restart."""
    from engine.config import ConfigInvalid, default_root
    from engine.gamecontroller import Receiver
    from engine.run import FileWorld, RunLoop, SimWorld, run

    if bool(world_file) == use_sim:
        raise click.UsageError("give either --world FILE or --sim")
    root = root_of(ctx) or default_root()
    chosen = ctx.find_root().params.get("profile")
    try:
        loop = RunLoop(
            root,
            profile_of(ctx),
            follow_active=chosen is None,
            formation=formation,
            team_number=team_number,
        )
    except ConfigInvalid as exc:
        fail_invalid(exc, "in the config")
    except KeyError as exc:
        raise click.BadParameter(str(exc).strip("'\""), param_hint="--formation") from None
    if use_sim:
        from villa_cli.sim_cmds import load_other

        source: SimWorld | FileWorld = SimWorld(loop.config, load_other(None))
    else:
        source = FileWorld(world_file, loop.config)
    out = open_log(out_file) if out_file else sys.stdout
    receiver = None
    if not no_gc:
        try:
            receiver = Receiver(gc_port, gc_bind).open()
        except OSError as exc:
            fail(
                f"cannot listen on {gc_bind}:{gc_port}: {exc.strerror or exc}; "
                "use --gc-port or --no-gc"
            )

    def emit(record: dict) -> None:
        out.write(json.dumps(record, separators=(",", ":")) + "\n")
        out.flush()

    returns = None
    if receiver is not None:
        from engine.gamecontroller import ReturnSender

        returns = ReturnSender()
    try:
        run(loop, source, receiver, rate, ticks, emit, returns)
    except KeyboardInterrupt:
        pass
    finally:
        if receiver is not None:
            click.echo(
                f"villa run: {loop.tick_count} ticks; GameController packets "
                f"{receiver.received} received, {receiver.dropped} dropped; "
                f"{returns.sent if returns else 0} return packets sent",
                err=True,
            )
            receiver.close()
        if out_file:
            out.close()


def open_log(path: Path):
    """The --out stream, appended to (its folder made if need be), or a one-line failure."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        return open(path, "a", encoding="utf-8")
    except OSError as exc:
        fail(f"cannot write {path}: {exc.strerror or exc}; give another --out")


@cli.group()
def gc() -> None:
    """Listen to or rehearse with GameController packets (versions 7 and 18)."""


def describe(state) -> str:
    from engine.gamecontroller import SUBSTITUTE

    def out(t) -> list[int]:  # penalised players; substitutes are not on the field anyway
        return [i + 1 for i, p in enumerate(t.penalties) if p[0] not in (0, SUBSTITUTE)]

    teams = "  ".join(
        f"team {t.number}: {t.score}"
        + (f" (penalised {out(t)})" if out(t) else "")
        + (f", keeper {t.goalkeeper}" if t.goalkeeper else "")
        + (f", {t.message_budget} messages left" if t.message_budget is not None else "")
        for t in state.teams
    )
    kick = "drop ball" if state.kicking_team is None else f"team {state.kicking_team}"
    extra = f", set play {state.set_play}" if state.set_play != "none" else ""
    if state.secondary_time:
        extra += f" ({state.secondary_time} s)"
    if state.competition_phase is not None:
        extra += f", {state.competition_phase.replace('_', ' ')}"
        if state.competition_type != "normal":
            extra += f" ({state.competition_type.replace('_', ' ')})"
    return (
        f"v{state.version} {state.state:<8} half {state.half}  {state.secs_remaining:>4} s  "
        f"kickoff {kick}{extra}  |  {teams}"
    )


@gc.command("listen")
@click.option("--port", type=click.IntRange(0, 65535), default=3838, show_default=True)
@click.option("--bind", default="0.0.0.0", show_default=True)
@click.option(
    "--seconds",
    type=FiniteRange(min=0, min_open=True),
    help="Stop after this long (default: until Ctrl-C).",
)
@click.option(
    "--format", "fmt", type=click.Choice(["text", "json"]), default="text", show_default=True
)
def gc_listen(port: int, bind: str, seconds: float | None, fmt: str) -> None:
    """Print the decoded game state whenever it changes."""
    import dataclasses

    from engine.gamecontroller import Receiver

    try:
        rx = Receiver(port, bind).open()
    except OSError as exc:
        fail(f"cannot listen on {bind}:{port}: {exc.strerror or exc}; use --port")
    last = None
    end = None if seconds is None else time.monotonic() + seconds
    try:
        while end is None or time.monotonic() < end:
            state = rx.poll()
            if state is not None and state.summary() != last:
                last = state.summary()
                click.echo(
                    json.dumps(dataclasses.asdict(state)) if fmt == "json" else describe(state)
                )
            time.sleep(0.02)
    except KeyboardInterrupt:
        pass
    finally:
        rx.close()
        reasons = ", ".join(f"{k}: {v}" for k, v in sorted(rx.drop_reasons.items()))
        click.echo(
            f"{rx.received} packets received, {rx.dropped} dropped"
            f"{' (' + reasons + ')' if reasons else ''}",
            err=True,
        )


def loopback(host: str) -> str:
    try:
        addr = socket.gethostbyname(host)
    except OSError:
        raise click.BadParameter(f"cannot resolve '{host}'", param_hint="--host") from None
    if not ipaddress.ip_address(addr).is_loopback:
        raise click.BadParameter(
            "gc send only sends on loopback (127.0.0.0/8); the real "
            "GameController broadcasts on the field network",
            param_hint="--host",
        )
    return addr


@gc.command("send")
@click.option("--host", default="127.0.0.1", show_default=True, help="A loopback address.")
@click.option("--port", type=click.IntRange(1, 65535), default=3838, show_default=True)
@click.option(
    "--version", "version", type=click.Choice(["7", "18"]), default="18", show_default=True
)
@click.option(
    "--team",
    "team",
    type=click.IntRange(0, 255),
    default=0,
    show_default=True,
    help="Our team number.",
)
@click.option("--opponent", type=click.IntRange(0, 255), default=99, show_default=True)
@click.option(
    "--state",
    type=click.Choice(STATE_CHOICES + ["rehearsal"]),
    default="rehearsal",
    show_default=True,
    help="A fixed state, or 'rehearsal': initial, ready, set, then playing.",
)
@click.option(
    "--kickoff", type=click.Choice(["us", "them", "drop"]), default="us", show_default=True
)
@click.option(
    "--score",
    nargs=2,
    type=click.IntRange(0, 255),
    default=(0, 0),
    show_default=True,
    help="Our goals and theirs.",
)
@click.option(
    "--secs",
    type=click.IntRange(0, 32767),
    default=600,
    show_default=True,
    help="Seconds remaining.",
)
@click.option(
    "--penalised",
    type=click.IntRange(1, 20),
    multiple=True,
    help="Our penalised player numbers (1-11 in version 7 packets, 1-20 in version 18).",
)
@click.option("--interval", type=FiniteRange(min=0.01), default=0.5, show_default=True)
@click.option("--count", type=click.IntRange(min=1), default=20, show_default=True)
def gc_send(
    host, port, version, team, opponent, state, kickoff, score, secs, penalised, interval, count
) -> None:
    """Send GameController packets on loopback, to rehearse without the real GameController."""
    from engine.gamecontroller import V7_PLAYERS, V18_PLAYERS, build

    addr = loopback(host)
    slots = V7_PLAYERS if int(version) == 7 else V18_PLAYERS
    if any(n > slots for n in penalised):
        raise click.BadParameter(
            f"a version {version} packet has players 1-{slots}", param_hint="'--penalised'"
        )
    kicking = {"us": team, "them": opponent, "drop": None}[kickoff]
    plan = (
        ["initial"] * 2 + ["ready"] * 4 + ["set"] * 2 + ["playing"] * max(0, count - 8)
        if state == "rehearsal"
        else [state] * count
    )[:count]
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    left = secs
    try:
        for i, st in enumerate(plan):
            pkt = build(
                int(version),
                st,
                True,
                left,
                kicking,
                ((team, score[0]), (opponent, score[1])),
                {team: list(penalised)},
                packet_number=i,
            )
            s.sendto(pkt, (addr, port))
            click.echo(f"sent v{version} {st} {left} s to {addr}:{port}")
            if st == "playing":
                left = max(0, left - round(interval))
            if i + 1 < len(plan):
                time.sleep(interval)
    finally:
        s.close()
