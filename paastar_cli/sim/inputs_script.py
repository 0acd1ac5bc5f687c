"""Replayable inputs: the controller's plan for a PAA* path as a per-tick input script.

The controller (:mod:`paastar_cli.sim.controller`) drives the simulator one step at a time;
this module keeps those inputs as an :class:`InputScript` — for every tick, the buttons held
and where the agent is expected to be at the end of the tick — so that a game, an agent or a
test can replay the route and compare. ``paastar path --inputs out.json|out.csv`` writes it;
``--verify`` replays exactly that script (:func:`replay_script`). docs/inputs.md documents the
format.

Buttons are named by a :class:`Controls` scheme chosen per profile. The default scheme,
``keyboard``, has ``left``, ``right``, ``up``, ``down`` and ``jump`` (``up``/``down`` climb
ladders; ``down`` + ``jump`` drops through a one-way platform); paastar's model steers with an analog
stick (the horizontal speed is any fraction of the run speed), so a tick where the
controller used less than full speed also carries ``move``, the signed fraction (and
``climb``, the fraction of the climb speed on a ladder, up negative). The
``mario-ai`` scheme names the Mario AI Framework's buttons (``LEFT``, ``RIGHT``, ``DOWN``,
``SPEED``, ``JUMP``, in the order of its ``MarioActions`` enum), for a profile of that
framework's own per-tick physics.

``jump`` is *held* from the take-off tick for as long as the agent rises, as a player holds
the button for a full jump; in paastar's simulator the jump is one impulse given on the
take-off tick, and holding the button in the air changes nothing.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import UsageError
from .controller import VerifyResult
from .simulator import DEFAULT_DT, Simulator, simulator_for

FORMAT = "paastar-inputs"
VERSION = 1
POSITION_TOLERANCE = 1e-5  # file cells: how far a replay may drift from the expected position
# Decimals of the expected positions in the files (a micro-cell); ``move`` is written exactly
# (shortest round-trip repr), since a replay must give the simulator the very same number.
_DIGITS = 6


@dataclass(frozen=True)
class Controls:
    """A button vocabulary: how a simulator input ``(move, jump)`` reads as buttons.

    ``left``, ``right``, ``jump`` name the buttons for the three intents; ``run`` (optional)
    is held together with a direction (the Mario AI Framework's SPEED, without which Mario
    walks at half speed); ``buttons`` lists every button of the scheme in its canonical order
    (the CSV's columns). ``analog``: the horizontal input is a fraction, written as ``move``
    when it is not 0 or ±1.
    """

    name: str
    buttons: tuple[str, ...]
    left: str
    right: str
    jump: str
    run: str | None = None
    analog: bool = True
    up: str | None = None  # climbs a ladder (None: the scheme has no such button)
    down: str | None = None  # climbs down; with jump, drops through a one-way platform

    def press(self, move: float, jump: bool, climb: float = 0.0) -> tuple[str, ...]:
        """The buttons held for one tick, in canonical order.

        >>> KEYBOARD.press(0.25, True), KEYBOARD.press(0.0, True, 1.0)
        (('right', 'jump'), ('down', 'jump'))
        >>> MARIO_AI.press(-1.0, False)
        ('LEFT', 'SPEED')
        """
        held = set()
        if move > 0:
            held.add(self.right)
        elif move < 0:
            held.add(self.left)
        if move and self.run is not None:
            held.add(self.run)
        if jump:
            held.add(self.jump)
        vertical = self.up if climb < 0 else self.down if climb > 0 else None
        if climb and vertical is None:
            raise ValueError(f"controls {self.name!r} have no button to climb {'up' if climb < 0 else 'down'}")
        if vertical is not None:
            held.add(vertical)
        return tuple(b for b in self.buttons if b in held)

    def vertical(self, buttons: Sequence[str], climb: float | None = None) -> float:
        """The vertical input (-1 up .. +1 down) that ``buttons`` (and the analog ``climb``,
        when given) stand for.

        >>> KEYBOARD.vertical(["up"]), KEYBOARD.vertical(["down"], 0.5), KEYBOARD.vertical([])
        (-1.0, 0.5, 0.0)
        """
        direction = (self.down is not None and self.down in buttons) - (self.up is not None and self.up in buttons)
        if climb is None:
            return float(direction)
        if direction and math.copysign(1.0, climb) != direction:
            raise ValueError(f"climb {climb} points against the buttons {list(buttons)}")
        return float(climb)

    def read(self, buttons: Sequence[str], move: float | None = None) -> tuple[float, bool]:
        """The simulator input ``(move, jump)`` that ``buttons`` (and the analog ``move``, when
        given) stand for. Unknown button names are errors.

        >>> KEYBOARD.read(["right"]), KEYBOARD.read(["right"], 0.5), KEYBOARD.read([])
        ((1.0, False), (0.5, False), (0.0, False))
        """
        unknown = [b for b in buttons if b not in self.buttons]
        if unknown:
            raise ValueError(
                f"unknown button {unknown[0]!r} for controls {self.name!r} "
                f"(known: {', '.join(self.buttons)})"
            )
        direction = (self.right in buttons) - (self.left in buttons)
        if move is None:
            move = float(direction)
        elif direction and math.copysign(1.0, move) != direction:
            raise ValueError(f"move {move} points against the buttons {list(buttons)}")
        return float(move), self.jump in buttons

    def flags(self, buttons: Sequence[str]) -> list[bool]:
        """One boolean per button of the scheme, in canonical order (for the Mario AI
        Framework: the ``boolean[5]`` action array an agent returns each tick).

        >>> MARIO_AI.flags(["RIGHT", "SPEED", "JUMP"])
        [False, True, False, True, True]
        """
        return [b in buttons for b in self.buttons]


KEYBOARD = Controls(
    "keyboard", ("left", "right", "up", "down", "jump"), "left", "right", "jump", up="up", down="down"
)
# The Mario AI Framework's MarioActions enum: LEFT(0), RIGHT(1), DOWN(2), SPEED(3), JUMP(4).
# paastar moves at the profile's run speed, which in that framework needs SPEED held.
MARIO_AI = Controls(
    "mario-ai",
    ("LEFT", "RIGHT", "DOWN", "SPEED", "JUMP"),
    "LEFT",
    "RIGHT",
    "JUMP",
    run="SPEED",
    analog=False,
    down="DOWN",
)
CONTROLS = {c.name: c for c in (KEYBOARD, MARIO_AI)}
# Profiles whose game has its own buttons; every other profile uses the keyboard.
PROFILE_CONTROLS = {"mario-ai-small": MARIO_AI}


def controls_for(profile: str | None) -> Controls:
    """The button scheme of a profile (by name).

    >>> controls_for("mario-ai-small").name, controls_for("default").name
    ('mario-ai', 'keyboard')
    """
    return PROFILE_CONTROLS.get(profile or "", KEYBOARD)


@dataclass(frozen=True)
class Tick:
    """One tick: the buttons held during it, the analog ``move`` when it was a fraction
    (None otherwise), and the expected position at the end of the tick (file cells: the
    left edge and the bottom edge of the agent's box, y growing downward)."""

    tick: int
    buttons: tuple[str, ...]
    x: float
    y: float
    move: float | None = None
    # the take-off tick of a variable jump lower than the full one: its take-off speed
    # (file cells/s; paastar's simulator gives the jump as one impulse)
    jump_speed: float | None = None
    # a tick that climbed at less than the full climb speed: the signed fraction (up negative)
    climb: float | None = None


@dataclass(frozen=True)
class InputScript:
    """The inputs of one route, tick by tick, and where they lead (see docs/inputs.md)."""

    tick_rate: float  # ticks per second
    controls: Controls
    start: tuple[float, float]  # position before tick 0 (file cells, box bottom-left)
    from_cell: tuple[int, int]  # the route's start and goal cells (file cells)
    to_cell: tuple[int, int]
    agent: tuple[int, int]  # the agent's box, cells
    ticks: tuple[Tick, ...]
    executed: bool  # the controller reached the goal with these inputs
    level: str = ""

    @property
    def dt(self) -> float:
        """Seconds per tick."""
        return 1.0 / self.tick_rate

    def inputs(self) -> list[tuple[float, bool]]:
        """The simulator inputs ``(move, jump)`` of every tick."""
        return [self.controls.read(t.buttons, t.move) for t in self.ticks]

    def climbs(self) -> list[float]:
        """The vertical input ``climb`` of every tick (-1 up .. +1 down)."""
        return [self.controls.vertical(t.buttons, t.climb) for t in self.ticks]

    # Files --------------------------------------------------------------------------------

    def to_json(self) -> dict:
        """The script as JSON-ready data (the file format ``--inputs`` writes)."""
        ticks = []
        for t in self.ticks:
            item: dict = {"tick": t.tick, "buttons": list(t.buttons), "x": t.x, "y": t.y}
            if t.move is not None:
                item["move"] = t.move
            if t.jump_speed is not None:
                item["jump_speed"] = t.jump_speed
            if t.climb is not None:
                item["climb"] = t.climb
            ticks.append(item)
        return {
            "format": FORMAT,
            "version": VERSION,
            "level": self.level,
            "controls": self.controls.name,
            "buttons": list(self.controls.buttons),
            "tick_rate": self.tick_rate,
            "units": "cells",
            "position": "left and bottom edges of the agent's box, y down, after the tick",
            "agent": list(self.agent),
            "from": list(self.from_cell),
            "to": list(self.to_cell),
            "start": {"x": self.start[0], "y": self.start[1]},
            "executed": self.executed,
            "ticks": ticks,
        }

    def to_csv(self) -> str:
        """One row per tick: ``tick``, ``t`` (seconds at the end of the tick), one 0/1 column
        per button of the scheme, ``move`` (analog schemes; empty when the buttons say it),
        ``climb`` (only in a script that climbs at a fraction of the climb speed), ``x``, ``y``."""
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        analog = self.controls.analog
        climbs = analog and any(t.climb is not None for t in self.ticks)  # a route on ladders
        w.writerow(
            ["tick", "t", *self.controls.buttons, *(["move"] if analog else []),
             *(["climb"] if climbs else []), "x", "y"]
        )
        for t in self.ticks:
            row: list = [t.tick, _num((t.tick + 1) / self.tick_rate)]
            row += [int(f) for f in self.controls.flags(t.buttons)]
            if analog:
                row.append("" if t.move is None else repr(t.move))
            if climbs:
                row.append("" if t.climb is None else repr(t.climb))
            row += [_num(t.x), _num(t.y)]
            w.writerow(row)
        return out.getvalue()

    def render(self, suffix: str) -> str:
        """The file text for ``suffix`` (``.json`` or ``.csv``)."""
        if suffix.lower() == ".json":
            # Readable and diffable: the header one key a line, then one tick a line.
            doc = self.to_json()
            ticks = doc.pop("ticks")
            head = ",\n".join(f" {json.dumps(k)}: {json.dumps(v)}" for k, v in doc.items())
            body = ",\n".join(f"  {json.dumps(t)}" for t in ticks)
            return "{\n" + head + ',\n "ticks": [\n' + body + "\n ]\n}\n"
        if suffix.lower() == ".csv":
            return self.to_csv()
        raise ValueError(f"--inputs writes .json or .csv files, not {suffix or 'no suffix'!r}")

    @classmethod
    def from_json(cls, doc: dict) -> InputScript:
        """Read back :meth:`to_json` (round trip; errors name the offending tick)."""
        if doc.get("format") != FORMAT:
            raise ValueError(f"not a {FORMAT} document")
        controls = CONTROLS.get(doc.get("controls", ""))
        if controls is None:
            raise ValueError(f"unknown controls {doc.get('controls')!r}")
        ticks = []
        for i, t in enumerate(doc["ticks"]):
            if t.get("tick") != i:
                raise ValueError(f"ticks[{i}]: tick {t.get('tick')!r}, expected {i}")
            controls.read(t["buttons"], t.get("move"))
            controls.vertical(t["buttons"], t.get("climb"))
            ticks.append(
                Tick(
                    i, tuple(t["buttons"]), t["x"], t["y"], t.get("move"), t.get("jump_speed"), t.get("climb")
                )
            )
        return cls(
            tick_rate=float(doc["tick_rate"]),
            controls=controls,
            start=(doc["start"]["x"], doc["start"]["y"]),
            from_cell=tuple(doc["from"]),
            to_cell=tuple(doc["to"]),
            agent=tuple(doc["agent"]),
            ticks=tuple(ticks),
            executed=bool(doc["executed"]),
            level=doc.get("level", ""),
        )


def _gap(a: float, b: float, period: float) -> float:
    """``|a - b|``, measured around a map that wraps when ``period`` is not 0."""
    d = abs(a - b)
    if period:
        d %= period
        d = min(d, period - d)
    return d


def _num(v: float) -> str:
    return f"{round(v, _DIGITS):.{_DIGITS}f}".rstrip("0").rstrip(".")


def _r(v: float) -> float:
    v = round(v, _DIGITS)
    return 0.0 if v == 0 else v


def script_of(
    verify,
    problem,
    from_cell: tuple[int, int],
    to_cell: tuple[int, int],
    controls: Controls = KEYBOARD,
) -> InputScript:
    """The input script of a controller replay (a
    :class:`~paastar_cli.sim.controller.VerifyResult`) of ``problem``'s route from
    ``from_cell`` to ``to_cell`` (file cells)."""
    traj, inputs = verify.trajectory, verify.inputs
    if len(traj) != len(inputs) + 1:
        raise ValueError(f"{len(inputs)} inputs for {len(traj)} trajectory samples")
    ticks: list[Tick] = []
    n = problem.factor
    launches = getattr(problem, "launches", ())
    for k, (move, jump, *vertical) in enumerate(inputs):
        climb = float(vertical[0]) if vertical else 0.0
        _t, x, y = traj[k + 1]
        y0 = traj[k][2]
        # Hold jump from the take-off tick while the box rises (y decreasing); not while it
        # climbs (a ladder lets go of a fresh press only, but a script reads better so), nor
        # where mid-air launches exist: an air jump or kick is a fresh press in the air, which
        # a held button would swallow.
        held = bool(jump) or (
            bool(ticks) and controls.jump in ticks[-1].buttons and y < y0 - 1e-12 and not climb
            and not launches
        )
        partial = controls.analog and move not in (0.0, 1.0, -1.0)
        speed = None if jump is True or jump is False else _r(float(jump) / n)
        part_climb = float(climb) if climb not in (0.0, 1.0, -1.0) else None
        ticks.append(
            Tick(
                k, controls.press(move, held, climb), _r(x), _r(y), float(move) if partial else None, speed,
                part_climb,
            )
        )
    start = traj[0]
    return InputScript(
        tick_rate=1.0 / verify.dt,
        controls=controls,
        start=(_r(start[1]), _r(start[2])),
        from_cell=(int(from_cell[0]), int(from_cell[1])),
        to_cell=(int(to_cell[0]), int(to_cell[1])),
        agent=(int(problem.agent[0]), int(problem.agent[1])),
        ticks=tuple(ticks),
        executed=verify.executed,
        level=problem.level.source,
    )


def script_for(
    problem, result, dt: float = DEFAULT_DT, controls: Controls = KEYBOARD
) -> InputScript:
    """Synthesize the controller's inputs for a found PAA* ``result`` of ``problem``."""
    return synthesize(problem, result, dt, controls).script


@dataclass(frozen=True)
class ScriptReplay:
    """What replaying a script open-loop in the simulator gave."""

    ticks: int  # ticks replayed
    reached: bool  # alive, on the ground, aligned with the script's goal cell at the end
    max_deviation: float  # file cells, the largest gap between simulated and expected positions
    first_deviation: int | None  # the first tick beyond POSITION_TOLERANCE, or None
    end: tuple[float, float]  # the final position, file cells
    died: bool

    def to_json(self) -> dict:
        """The replay as JSON-ready data."""
        return {
            "ticks": self.ticks,
            "reached": self.reached,
            "max_deviation": _r(self.max_deviation),
            "first_deviation": self.first_deviation,
            "end": [_r(self.end[0]), _r(self.end[1])],
            "died": self.died,
        }


def replay_script(problem, script: InputScript, sim: Simulator | None = None) -> ScriptReplay:
    """Play ``script`` tick by tick in the simulator of ``problem`` — no controller, no
    feedback: only the buttons — and compare every position with the script's."""
    n = problem.factor
    if sim is None:
        sim = simulator_for(problem, script.dt)
    elif abs(sim.dt * script.tick_rate - 1.0) > 1e-9:
        raise ValueError(f"simulator steps {1 / sim.dt:g} ticks/s, the script {script.tick_rate:g}")
    k = getattr(problem, "top_rows", 0)  # sky rows above the map (top = open)
    fine = (round(script.start[0] * n), round((script.start[1] + k) * n) - 1)
    s = sim.spawn(fine)
    worst, first = 0.0, None
    world = sim.world
    px = world.width / n if world.wrap_x else 0.0  # a map that wraps: compare around it
    py = world.height / n if world.wrap_y else 0.0
    for tick, (move, jump), climb in zip(script.ticks, script.inputs(), script.climbs(), strict=False):
        press = tick.jump_speed * n if (jump and tick.jump_speed is not None) else jump
        sim.step(s, move, press, climb)
        d = max(_gap(s.x / n, tick.x, px), _gap(s.y / n - k, tick.y, py))
        worst = max(worst, d)
        if first is None and d > POSITION_TOLERANCE:
            first = tick.tick
        if not s.alive:
            break
    ex, ey = s.x / n, s.y / n - k
    if px:
        ex %= px
    if py:
        ey = (ey + k) % py - k
    # At rest on the ground (or holding on to a ladder) with the box's bottom-left corner in
    # the goal cell.
    tol = POSITION_TOLERANCE
    cell = (math.floor(ex + tol), math.ceil(ey - tol) - 1)
    if px:
        cell = (cell[0] % round(px), cell[1])
    reached = s.alive and (s.grounded or s.climbing) and cell == tuple(script.to_cell)
    return ScriptReplay(len(script.ticks), bool(reached), worst, first, (ex, ey), not s.alive)


@dataclass(frozen=True)
class RouteVerification:
    """``--verify`` of one route: the controller's closed-loop replay, the input script it
    produced, and the open-loop replay of that script (the verdict's evidence)."""

    controller: VerifyResult  # the closed-loop replay
    script: InputScript
    replay: ScriptReplay

    @property
    def executed(self) -> bool:
        """The script, replayed without feedback, brings the agent to the goal, on the
        positions it promises."""
        return self.replay.reached and self.replay.first_deviation is None


def synthesize(
    problem, result, dt: float = DEFAULT_DT, controls: Controls = KEYBOARD
) -> RouteVerification:
    """Synthesize the inputs of a found PAA* ``result`` and replay them open-loop."""
    from .controller import verify_path

    if not result.found:
        raise ValueError(f"no path to script ({result.status})")
    v = verify_path(problem, result, dt)
    a, b = result.steps[0], result.steps[-1]
    script = script_of(v, problem, (a.x, a.y), (b.x, b.y), controls)
    return RouteVerification(v, script, replay_script(problem, script))


SUFFIXES = (".json", ".csv")


def check_script_path(path: Path, inputs: Sequence[Path] = ()) -> None:
    """Refuse, before any work, an ``--inputs`` path that cannot take a script: a suffix
    other than .json/.csv, a missing folder, a directory, or one of the command's inputs."""
    if path.suffix.lower() not in SUFFIXES:
        raise UsageError(
            f"{path}: --inputs writes a .json or .csv file, not {path.suffix or 'no suffix'}"
        )
    if not path.absolute().parent.is_dir():
        raise UsageError(f"{path}: cannot write the input script: its folder does not exist")
    if path.is_dir():
        raise UsageError(f"{path}: cannot write the input script: it is a directory")
    for p in inputs:
        if p.exists() and p.resolve() == path.resolve():
            raise UsageError(f"{path}: refusing to overwrite {p} with the input script")


def write_script(script: InputScript, path: Path) -> None:
    """Write ``script`` to ``path`` (JSON or CSV by its suffix), whole or not at all."""
    from ..atomic import write_bytes_atomic

    write_bytes_atomic(path, script.render(path.suffix).encode("utf-8"), what="the input script")


__all__ = [
    "CONTROLS",
    "KEYBOARD",
    "MARIO_AI",
    "Controls",
    "InputScript",
    "RouteVerification",
    "ScriptReplay",
    "Tick",
    "check_script_path",
    "controls_for",
    "replay_script",
    "script_for",
    "script_of",
    "synthesize",
    "write_script",
]
