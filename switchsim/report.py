"""What the command line shows of a match: its progress bar and the one-screen report of its summary."""

from __future__ import annotations

from typing import Any

from arena.dimensions import Team


def format_summary(summary: dict[str, Any], out_dir=None) -> str:
    """A one-screen report of a summary."""
    lines = []
    status = "complete" if summary.get("complete") else f"INCOMPLETE: {summary.get('error')}"
    m = summary["config"]["match"]
    lines.append(f"switchsim match — {m['minutes']:g} min, seed {m['seed']}, blue {m['team_size']} "
                 f"({m['coordination']}), opponents {m['opponents']}, perception {m['perception']}, "
                 f"rules {m['rules']}: {status}")
    g = summary.get("goals", {})
    lines.append("  goals              " + "  ".join(f"{team} {g.get(team, 0)}" for team in Team))
    for key, label in (("goal_times", "goal times (s)"), ("role_switches", "role switches"),
                       ("seconds_no_striker", "s with no striker"),
                       ("seconds_multiple_strikers", "s with >1 striker"),
                       ("time_to_first_touch_s", "first touch (s)"), ("falls", "falls"),
                       ("fallen_robot_penalties", "fallen, taken off"),
                       ("penalties", "penalties"), ("messages", "messages"),
                       ("detections", "detections")):
        if key in summary:
            lines.append(f"  {label:<19}{_compact(summary[key])}")
    if "wall_time_s" in summary:
        lines.append(f"  wall time          {summary['wall_time_s']:.1f} s "
                     f"({summary['real_time_factor']:.2f}x real time)")
    if out_dir is not None:
        lines.append(f"  outputs            {out_dir}/summary.json, events.jsonl, trace.npz")
    return "\n".join(lines)


def _compact(value: Any) -> str:
    if isinstance(value, dict):
        return ", ".join(f"{k} {_compact(v)}" for k, v in value.items())
    if isinstance(value, float):
        return f"{value:.2f}"
    if isinstance(value, list):
        return "[" + ", ".join(_compact(v) for v in value[:12]) + (", …" if len(value) > 12 else "") + "]"
    return str(value)


class GameProgress:
    """A progress bar in whole game seconds (tqdm, on stderr; gone when closed)."""

    def __init__(self, total_s: float, desc: str = "match"):
        from tqdm import tqdm

        self._bar = tqdm(total=round(total_s), unit="game s", desc=desc, leave=False,
                         bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} game s [{elapsed}<{remaining}]")
        self._shown = 0

    def show(self, t: float) -> None:
        """The match has reached game time t."""
        if int(t) > self._shown:
            self._bar.update(int(t) - self._shown)
            self._shown = int(t)

    def close(self) -> None:
        self._bar.close()
