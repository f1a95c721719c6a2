"""SPL GameController packets, version 7 (RoboCup 2013, 116 bytes) and version 18 (current,
118 bytes), little-endian, into one game-state type (spl-facts section 7). Anything else is
rejected with PacketError; `Receiver` counts and drops such packets and never raises."""

from __future__ import annotations

import errno
import socket
import struct
from dataclasses import dataclass, field

from .geometry import to_robot_frame

HEADER = b"RGme"
PORT = 3838
RETURN_HEADER = b"RGrt"
RETURN_PORT = 3939  # robots send RoboCupGameControlReturnData here, about once a second
RETURN_VERSION = 4
RETURN_FORMAT = "<4sBBBB3ff2f"  # header, version, player, team, fallen, pose, ball age, ball
STATES = ("initial", "ready", "set", "playing", "finished", "standby")
V18_PUSHING = 2  # RoboCupGameControlData.h v18: PENALTY_SPL_PLAYER_PUSHING (5 is illegal position)
SUBSTITUTE = 14  # PENALTY_SUBSTITUTE, v7 and v18: a player number beyond the players on the field
SET_PLAYS = ("none", "goal_kick", "pushing_free_kick", "corner_kick", "kick_in", "penalty_kick")
GAME_PHASES = ("normal", "penalty_shootout", "overtime", "timeout")
V7_SIZE, V18_SIZE = 116, 118
V7_PLAYERS, V18_PLAYERS = 11, 20


class PacketError(ValueError):
    """A datagram that is not a GameController packet villa understands."""


@dataclass(frozen=True)
class TeamInfo:
    number: int
    colour: int
    score: int
    penalties: tuple[tuple[int, int], ...]  # per player (penalty code, seconds till unpenalised)
    goalkeeper: int | None = None  # v18: the goalkeeper's player number
    goalkeeper_colour: int | None = None  # v18
    message_budget: int | None = None  # v18: team messages left in the game
    single_shots: int | None = None  # v18: penalty shots, one bit each

    def penalised(self, player: int) -> bool:
        """Player numbers start at 1."""
        return 0 < player <= len(self.penalties) and self.penalties[player - 1][0] != 0


@dataclass(frozen=True)
class GameState:
    version: int
    state: str
    first_half: bool
    secs_remaining: int
    kicking_team: int | None  # team number; None for a drop ball / nobody
    teams: tuple[TeamInfo, TeamInfo]
    players_per_team: int
    set_play: str = "none"
    game_phase: str = "normal"
    packet_number: int | None = None
    competition_phase: str | None = None  # v18: 'round_robin' or 'playoff'
    competition_type: str | None = None  # v18: 'normal' or 'most_passes'
    secondary_time: int | None = None  # v18: s, e.g. the time left of a set play
    drop_in_team: int | None = None  # v7: colour of the team that last caused a drop-in
    drop_in_time: int | None = None  # v7: s since the last drop-in

    @property
    def half(self) -> int:
        return 1 if self.first_half else 2

    def team(self, number: int) -> TeamInfo | None:
        return next((t for t in self.teams if t.number == number), None)

    def opponent(self, number: int) -> TeamInfo | None:
        return next((t for t in self.teams if t.number != number), None)

    def summary(self) -> tuple:
        """What a person watching would call a change (packet numbers aside)."""
        return (
            self.state,
            self.first_half,
            self.secs_remaining,
            self.kicking_team,
            self.set_play,
            tuple((t.number, t.score, t.penalties) for t in self.teams),
        )


def _pick(table: tuple[str, ...], value: int, what: str) -> str:
    if value >= len(table):
        raise PacketError(f"unknown {what} {value}")
    return table[value]


def parse(data: bytes) -> GameState:
    """Decode one datagram; raise PacketError for anything that is not a v7 or v18 packet."""
    if len(data) < 8:
        raise PacketError(f"too short ({len(data)} bytes)")
    if data[:4] != HEADER:
        raise PacketError("wrong header")
    if data[4] == 7 and data[5:8] == b"\x00\x00\x00":
        return _parse_v7(data)
    if data[4] == 18:
        return _parse_v18(data)
    raise PacketError(f"unknown version {data[4]}")


def _parse_v7(data: bytes) -> GameState:
    if len(data) != V7_SIZE:
        raise PacketError(f"a version 7 packet has {V7_SIZE} bytes, got {len(data)}")
    players, state, first_half, kickoff, secondary, drop_team, drop_time, secs = struct.unpack_from(
        "<BBBBBBHI", data, 8
    )
    teams = []
    for off in (20, 68):
        number, colour, _goal, score = struct.unpack_from("<BBBB", data, off)
        pens = struct.unpack_from("<" + "HH" * V7_PLAYERS, data, off + 4)
        teams.append(TeamInfo(number, colour, score, tuple(zip(pens[0::2], pens[1::2]))))
    if kickoff in (0, 1):  # a team colour: 0 blue, 1 red
        kicking = next((t.number for t in teams if t.colour == kickoff), None)
    elif kickoff == 2:
        kicking = None
    else:
        raise PacketError(f"unknown kickoff team {kickoff}")
    return GameState(
        7,
        _pick(STATES[:5], state, "state"),
        first_half == 1,
        secs,
        kicking,
        (teams[0], teams[1]),
        players,
        game_phase=_pick(GAME_PHASES[:3], secondary, "secondary state"),
        drop_in_team=drop_team,
        drop_in_time=drop_time,
    )


def _parse_v18(data: bytes) -> GameState:
    if len(data) != V18_SIZE:
        raise PacketError(f"a version 18 packet has {V18_SIZE} bytes, got {len(data)}")
    (
        _,
        packet,
        players,
        phase,
        ctype,
        game_phase,
        state,
        set_play,
        first_half,
        kicking,
        secs,
        secondary,
    ) = struct.unpack_from("<BBBBBBBBBBhh", data, 4)
    teams = []
    for off in (18, 68):
        number, colour, gk_colour, keeper, score, _pshot, single, budget = struct.unpack_from(
            "<BBBBBBHH", data, off
        )
        pens = struct.unpack_from("<" + "BB" * V18_PLAYERS, data, off + 10)
        teams.append(
            TeamInfo(
                number,
                colour,
                score,
                tuple(zip(pens[0::2], pens[1::2])),
                keeper,
                gk_colour,
                budget,
                single,
            )
        )
    return GameState(
        18,
        _pick(STATES, state, "state"),
        first_half == 1,
        secs,
        None if kicking == 255 else kicking,
        (teams[0], teams[1]),
        players,
        set_play=_pick(SET_PLAYS, set_play, "set play"),
        game_phase=_pick(GAME_PHASES, game_phase, "game phase"),
        packet_number=packet,
        competition_phase=_pick(("round_robin", "playoff"), phase, "competition phase"),
        competition_type=_pick(("normal", "most_passes"), ctype, "competition type"),
        secondary_time=secondary,
    )


def build(
    version: int,
    state: str = "playing",
    first_half: bool = True,
    secs: int = 600,
    kicking_team: int | None = None,
    teams: tuple[tuple[int, int], ...] = ((1, 0), (2, 0)),
    penalised: dict[int, list[int]] | None = None,
    packet_number: int = 0,
    players: int = 5,
) -> bytes:
    """A packet for rehearsals (`villa gc send`). teams: (number, score) pairs; penalised:
    team number -> player numbers (1-based) with a pushing penalty; player numbers beyond
    `players` are substitutes (penalty 14), as a GameController sends them."""
    penalised = penalised or {}
    s = STATES.index(state)
    if version == 7:
        colours = {n: i for i, (n, _) in enumerate(teams)}
        kick = colours.get(kicking_team, 2) if kicking_team is not None else 2
        out = HEADER + struct.pack(
            "<IBBBBBBHI", 7, players, s, int(first_half), kick, 0, 0, 0, secs
        )
        for i, (number, score) in enumerate(teams):
            out += struct.pack("<BBBB", number, i, 1, score)
            out += b"".join(
                struct.pack("<HH", *_penalty(p, players, penalised.get(number, ()), 2))
                for p in range(V7_PLAYERS)
            )
        return out
    if version == 18:
        out = HEADER + struct.pack(
            "<BBBBBBBBBBhh",
            18,
            packet_number & 0xFF,
            players,
            0,
            0,
            0,
            s,
            0,
            int(first_half),
            255 if kicking_team is None else kicking_team,
            secs,
            0,
        )
        for i, (number, score) in enumerate(teams):
            out += struct.pack("<BBBBBBHH", number, i, i + 2, 1, score, 0, 0, 1200)
            out += b"".join(
                struct.pack("<BB", *_penalty(p, players, penalised.get(number, ()), V18_PUSHING))
                for p in range(V18_PLAYERS)
            )
        return out
    raise ValueError("version must be 7 or 18")


def _penalty(index: int, players: int, pushed, pushing: int) -> tuple[int, int]:
    """(penalty code, seconds) of player index+1: pushing for 30 s, a substitute beyond the
    players on the field, else none."""
    if index + 1 in pushed:
        return pushing, 30
    return (SUBSTITUTE, 0) if index >= players else (0, 0)


MAX_DATAGRAM = 65536  # bytes: larger than any UDP payload, so oversized packets show their size


class PortInUse(OSError):
    """Another program listens on the GameController port."""


@dataclass
class Receiver:
    """A non-blocking UDP listener: `poll()` returns the newest valid state received since the
    last call (or None) and counts the packets it dropped."""

    port: int = PORT
    bind: str = "0.0.0.0"
    received: int = 0
    dropped: int = 0
    drop_reasons: dict[str, int] = field(default_factory=dict)
    sock: socket.socket | None = None
    source: str | None = None  # address of the last valid packet's sender

    def open(self) -> Receiver:
        """Bind the port alone (no SO_REUSEADDR): a second listener on it is an error, not a
        silent share of the packets; raises PortInUse."""
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            s.bind((self.bind, self.port))
        except OSError as exc:
            s.close()
            if exc.errno == errno.EADDRINUSE:
                raise PortInUse(
                    f"UDP port {self.port} is in use by another program (another `villa run` or "
                    "`villa gc listen`?); stop it first"
                ) from None
            raise
        s.setblocking(False)
        self.sock = s
        return self

    def close(self) -> None:
        if self.sock is not None:
            self.sock.close()
            self.sock = None

    def feed(self, data: bytes) -> GameState | None:
        """Decode one datagram; count and drop it if it is not a packet."""
        try:
            state = parse(data)
        except PacketError as exc:
            self.dropped += 1
            reason = str(exc).split(" (")[0]
            self.drop_reasons[reason] = self.drop_reasons.get(reason, 0) + 1
            return None
        self.received += 1
        return state

    def poll(self) -> GameState | None:
        latest = None
        while self.sock is not None:
            try:
                data, sender = self.sock.recvfrom(MAX_DATAGRAM)  # the true size of any datagram
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                self.dropped += 1
                break
            state = self.feed(data)
            if state is not None:
                latest, self.source = state, sender[0]
        return latest


def return_packet(
    player: int,
    team: int,
    fallen: bool,
    pose: tuple[float, float, float],
    ball_age: float | None,
    ball: tuple[float, float] | None,
) -> bytes:
    """A robot's return packet (RGrt version 4, 32 bytes): `pose` (x, y m, theta rad) in the
    field frame of the team (+x towards the goal it attacks), `ball` relative to the robot (m),
    `ball_age` seconds since it was seen (None: never, sent as -1). Lengths go out in mm."""
    bx, by = ball if ball is not None else (0.0, 0.0)
    return struct.pack(
        RETURN_FORMAT,
        RETURN_HEADER,
        RETURN_VERSION,
        player & 0xFF,
        team & 0xFF,
        int(bool(fallen)),
        pose[0] * 1000.0,
        pose[1] * 1000.0,
        pose[2],
        -1.0 if ball_age is None else float(ball_age),
        bx * 1000.0,
        by * 1000.0,
    )


class ReturnSender:
    """Sends each robot's return packet to the GameController that last spoke, about once a
    second (a GameController shows robots it does not hear from as offline)."""

    def __init__(self, port: int = RETURN_PORT, every: float = 1.0):
        self.port, self.every = port, every
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.last = -1e9
        self.sent = 0

    def maybe_send(self, now: float, address: str | None, team: int, world) -> None:
        if address is None or world is None or now - self.last < self.every:
            return
        self.last = now
        for r in world.robots:
            rel = None if r.ball is None else to_robot_frame(r.pose, r.ball)
            data = return_packet(
                r.number, team, r.fallen, r.pose, r.ball_age if r.ball is not None else None, rel
            )
            try:
                self.sock.sendto(data, (address, self.port))
                self.sent += 1
            except OSError:
                pass  # no route yet: the next second tries again

    def close(self) -> None:
        self.sock.close()
