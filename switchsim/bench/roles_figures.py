"""What a `bench roles` run measured: the figures of one match from its events and summary,
their aggregation over seeds, the issue's targets, and the table, CSV and plots.

`switchsim.bench.roles` plays the matches; this module only reads what they left.
(The columns are explained in that module's docstring.)
"""

from __future__ import annotations

import csv
import math
import pathlib
from typing import Any, Mapping, Sequence

RESTART_S = 3.0  # Seconds after a restart in which role changes are expected (the ball has moved).
HANDOVER_TARGET_S = 1.0  # The target for a handover after a placement.
TEAM = "blue"  # The team whose roles are measured.


def _field_players(names: Sequence[str]) -> list[str]:
    return [n for n in names if n.startswith(TEAM + "/") and not n.endswith("/1")]


def role_changes(events: Sequence[Mapping[str, Any]], players: Sequence[str]) -> list[dict[str, Any]]:
    """The role events of `players` that change a role (not the first role a robot takes)."""
    keep = set(players)
    return [e for e in events if e["type"] == "role" and e["robot"] in keep and e.get("old") is not None]


def restart_times(events: Sequence[Mapping[str, Any]]) -> list[float]:
    """Game times at which the ball was put back in play: kick-offs, ball to the centre, out, stuck."""
    return sorted(float(e["t"]) for e in events
                  if e["type"] in ("kickoff", "ball_to_centre", "ball_out", "ball_stuck"))


def outside_restarts(events: Sequence[Mapping[str, Any]], restarts: Sequence[float],
                     window: float = RESTART_S) -> list[Mapping[str, Any]]:
    """The events not within `window` seconds after a restart."""
    return [e for e in events if not any(0.0 <= e["t"] - r <= window for r in restarts)]


def open_play_figures(summary: Mapping[str, Any], events: Sequence[Mapping[str, Any]],
                      names: Sequence[str]) -> dict[str, float]:
    """The open-play row of one match, from its summary and events."""
    players = _field_players(names)
    duration = float(summary["game_time_s"])
    minutes = duration / 60.0
    changes = role_changes(events, players)
    restarts = restart_times(events)
    calm = outside_restarts(changes, restarts)
    strikers = [e for e in changes if e["new"] == "striker"]
    calm_strikers = [e for e in calm if e["new"] == "striker"]
    none = summary["seconds_no_striker"][TEAM]
    multi = summary["seconds_multiple_strikers"][TEAM]
    touches = summary["time_to_first_touch_s"]
    return {
        "game_s": duration,
        "goals": summary["goals"][TEAM],
        "one_striker": 1.0 - (none + multi) / duration,
        # The two ways to miss one striker, apart (the relay round's diagnosis, docs/coordination.md).
        "no_striker_s": none, "multi_striker_s": multi,
        "changes": len(changes), "changes_calm": len(calm),
        "changes_per_min": len(changes) / minutes, "calm_changes_per_min": len(calm) / minutes,
        "striker_changes": len(strikers), "striker_changes_calm": len(calm_strikers),
        "first_touch_s": sum(touches) / len(touches) if touches else math.nan,
        "first_touches": len(touches),
        "contact_s_per_min": summary["teammate_contact_s"][TEAM] / minutes,
    }


def striker_spells(events: Sequence[Mapping[str, Any]], end: float) -> dict[str, list[tuple[float, float]]]:
    """Each robot's spells as (self-believed) striker, [(start, stop), …], from all its role events."""
    spells: dict[str, list[tuple[float, float]]] = {}
    since: dict[str, float] = {}
    for e in sorted((e for e in events if e["type"] == "role"), key=lambda e: e["t"]):
        robot, t = e["robot"], float(e["t"])
        if e["new"] == "striker" and robot not in since:
            since[robot] = t
        elif e["new"] != "striker" and robot in since:
            spells.setdefault(robot, []).append((since.pop(robot), t))
    for robot, t in since.items():
        spells.setdefault(robot, []).append((t, end))
    return spells


def handover(spells: Mapping[str, Sequence[tuple[float, float]]], robot: str, t0: float, t1: float) -> float:
    """Seconds from `t0` until `robot` became striker for the rest of [t0, t1); inf if it never did."""
    for a, b in spells.get(robot, ()):
        if a <= t1 - 1e-9 and b >= t1 - 1e-9:
            return max(0.0, a - t0)
    return math.inf


def held_figures(summary: Mapping[str, Any], events: Sequence[Mapping[str, Any]], names: Sequence[str],
                 placements: Sequence[tuple[float, str]], end: float) -> dict[str, float]:
    """The held-robots row: handover delay and role changes per placement (the first one not counted)."""
    players = _field_players(names)
    changes = role_changes(events, players)
    spells = striker_spells([e for e in events if e["type"] == "role" and e["robot"] in players], end)
    delays, counts = [], []
    for k, (t0, robot) in enumerate(placements):
        t1 = placements[k + 1][0] if k + 1 < len(placements) else end
        if k == 0:
            continue  # The settling window: every robot takes its first role.
        delays.append(handover(spells, robot, t0, t1))
        counts.append(sum(1 for e in changes if t0 - 1e-9 <= e["t"] < t1 - 1e-9))
    duration = float(summary["game_time_s"])
    none = summary["seconds_no_striker"][TEAM]
    multi = summary["seconds_multiple_strikers"][TEAM]
    finite = [d for d in delays if math.isfinite(d)]
    return {
        "game_s": duration,
        "one_striker": 1.0 - (none + multi) / duration,
        "placements": len(delays),
        "handover_mean_s": sum(finite) / len(finite) if finite else math.inf,
        "handover_max_s": max(delays) if delays else math.nan,
        "handover_within_1s": sum(1 for d in delays if d <= HANDOVER_TARGET_S),
        "changes_per_placement": sum(counts) / len(counts) if counts else math.nan,
        "changes_max": max(counts) if counts else math.nan,
    }


def _mean(values: Sequence[float]) -> float:
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    return sum(v) / len(v) if v else math.nan


def _ci95(values: Sequence[float]) -> float:
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    if len(v) < 2:
        return math.nan
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    from scipy import stats
    return float(stats.t.ppf(0.975, len(v) - 1)) * sd / math.sqrt(len(v))


def aggregate(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """One line per (variant, perception, radio): open-play and held figures pooled over seeds."""
    keys = sorted({(r["variant"], r["perception"], r["radio"]) for r in rows},
                  key=lambda k: (k[1], k[2], k[0]))
    out = []
    for v, p, radio in keys:
        open_rows = [r for r in rows if (r["variant"], r["perception"], r["radio"]) == (v, p, radio)
                     and r["kind"] == "open"]
        held_rows = [r for r in rows if (r["variant"], r["perception"], r["radio"]) == (v, p, radio)
                     and r["kind"] == "held"]
        line: dict[str, Any] = {"variant": v, "perception": p, "radio": radio,
                                "n_open": len(open_rows), "n_held": len(held_rows)}
        if open_rows:
            goals = sum(r["goals"] for r in open_rows)
            line.update(
                one_striker=_mean([r["one_striker"] for r in open_rows]),
                changes_per_min=_mean([r["changes_per_min"] for r in open_rows]),
                calm_changes_per_min=_mean([r["calm_changes_per_min"] for r in open_rows]),
                calm_ci=_ci95([r["calm_changes_per_min"] for r in open_rows]),
                goals_per_match=goals / len(open_rows),
                striker_per_goal=sum(r["striker_changes"] for r in open_rows) / goals if goals else math.nan,
                calm_striker_per_goal=(sum(r["striker_changes_calm"] for r in open_rows) / goals
                                       if goals else math.nan),
                first_touch_s=_mean([r["first_touch_s"] for r in open_rows]),
                contact_s_per_min=_mean([r["contact_s_per_min"] for r in open_rows]))
        if held_rows:
            n = sum(r["placements"] for r in held_rows)
            line.update(
                held_one_striker=_mean([r["one_striker"] for r in held_rows]),
                handover_mean_s=_mean([r["handover_mean_s"] for r in held_rows]),
                handover_max_s=max(r["handover_max_s"] for r in held_rows),
                handover_within_1s=f"{sum(r['handover_within_1s'] for r in held_rows)}/{n}",
                held_changes=_mean([r["changes_per_placement"] for r in held_rows]),
                held_changes_max=max(r["changes_max"] for r in held_rows))
        out.append(line)
    return out


COLUMNS = [("variant", "variant", "s"), ("perception", "perception", "s"), ("radio", "radio", "s"),
           ("one_striker", "one striker", "%"), ("changes_per_min", "chg/min", ".1f"),
           ("calm_changes_per_min", "calm chg/min", ".2f"), ("calm_ci", "±", ".2f"),
           ("striker_per_goal", "str/goal", ".2f"), ("calm_striker_per_goal", "calm str/goal", ".2f"),
           ("goals_per_match", "goals", ".1f"), ("first_touch_s", "1st touch s", ".2f"),
           ("contact_s_per_min", "contact s/min", ".1f"),
           ("held_one_striker", "held 1 str", "%"), ("handover_mean_s", "handover s", ".2f"),
           ("handover_max_s", "worst s", ".2f"), ("handover_within_1s", "≤1 s", "s"),
           ("held_changes", "chg/plc", ".1f"), ("held_changes_max", "max", "g")]


# The targets (camera perception, 4 robots): (figure, bound, "<=" or ">=", radio or None for any).
ONE_STRIKER_TARGETS = {"none": 0.99, "loss30": 0.97, "burst40": 0.95}
TARGETS = (
    ("handover_max_s", HANDOVER_TARGET_S, "<=", "held: nearest robot striker within 1 s of every placement"),
    ("held_changes_max", 3, "<=", "held: at most 3 role changes in the team per placement"),
    ("calm_changes_per_min", 2.0, "<=", "open: role changes/min outside restarts"),
    ("calm_striker_per_goal", 0.5, "<=", "open: striker changes/goal outside restarts"),
)


def targets(lines: Sequence[Mapping[str, Any]]) -> list[tuple[str, str, float, str, bool]]:
    """The issue's targets for each camera line of `switch` variants: (line label, target, value,
    bound as text, met). Figures not measured (NaN, or not in the line) are left out."""
    out = []
    for line in lines:
        if line["perception"] != "camera" or line["variant"].startswith("noswitch"):
            continue
        label = f"{line['variant']} {line['perception']}/{line['radio']}"
        checks = [(key, bound, op, text) for key, bound, op, text in TARGETS]
        if line["radio"] in ONE_STRIKER_TARGETS:
            checks.append(("one_striker", ONE_STRIKER_TARGETS[line["radio"]], ">=",
                           f"open: exactly one believed striker, radio {line['radio']}"))
        for key, bound, op, text in checks:
            value = line.get(key)
            if not isinstance(value, (int, float)) or math.isnan(value):
                continue
            met = value <= bound if op == "<=" else value >= bound
            out.append((label, text, float(value), f"{op} {bound:g}", met))
    return out


def format_targets(rows: Sequence[tuple[str, str, float, str, bool]]) -> str:
    if not rows:
        return "targets: none measured (they are for camera perception)"
    width = max(len(r[0]) for r in rows)
    text = max(len(r[1]) for r in rows)
    body = [f"{label.ljust(width)}  {name.ljust(text)}  {value:8.3f} {bound:>8}  {'met' if met else 'NOT met'}"
            for label, name, value, bound, met in rows]
    return "targets (issue 13, camera):\n" + "\n".join(body)


def _fmt(value: Any, kind: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "–"
    if kind == "s":
        return str(value)
    if kind == "%":
        return f"{100 * value:.1f}%"
    return format(value, kind)


def format_table(lines: Sequence[Mapping[str, Any]]) -> str:
    header = [c[1] for c in COLUMNS]
    body = [[_fmt(line.get(key), kind) for key, _, kind in COLUMNS] for line in lines]
    widths = [max(len(r[k]) for r in [header, *body]) for k in range(len(header))]
    return "\n".join("  ".join(cell.rjust(w) for cell, w in zip(r, widths)) for r in [header, *body])


def write_csv(path: pathlib.Path, rows: Sequence[Mapping[str, Any]]) -> None:
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)


def write_plot(path: pathlib.Path, lines: Sequence[Mapping[str, Any]]) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("one_striker", "exactly one striker (share)"), ("calm_changes_per_min", "role changes/min, calm"),
              ("calm_striker_per_goal", "striker changes/goal, calm"), ("handover_mean_s", "held handover (s)"),
              ("held_changes", "held: role changes/placement"), ("first_touch_s", "time to first touch (s)")]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    labels = [f"{l['variant']}\n{l['perception']}/{l['radio']}" for l in lines]
    for ax, (key, title) in zip(axes.flat, panels):
        values = [l.get(key, math.nan) for l in lines]
        values = [v if isinstance(v, (int, float)) and math.isfinite(v) else 0.0 for v in values]
        ax.bar(range(len(values)), values, color=["C0" if l["perception"] == "camera" else "C1" for l in lines])
        ax.set_title(title)
        ax.set_xticks(range(len(values)), labels, rotation=90, fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_sweep_plot(path: pathlib.Path, lines: Sequence[Mapping[str, Any]], key: str) -> None:
    """The sweep's figures against the swept setting, one curve per variant, perception and radio."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("calm_changes_per_min", "role changes/min outside restarts"),
              ("calm_striker_per_goal", "striker changes/goal outside restarts"),
              ("one_striker", "exactly one striker (share)"), ("first_touch_s", "time to first touch (s)"),
              ("handover_mean_s", "held: handover (s)"), ("held_changes", "held: role changes/placement")]
    curves: dict[str, list[tuple[float, Mapping[str, Any]]]] = {}
    for line in lines:
        name, _, point = line["variant"].partition(f" {key}=")
        curves.setdefault(f"{name} {line['perception']}/{line['radio']}", []).append((float(point), line))
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    for ax, (metric, title) in zip(axes.flat, panels):
        for label, pts in sorted(curves.items()):
            pts.sort(key=lambda p: p[0])
            ax.plot([x for x, _ in pts], [l.get(metric, math.nan) for _, l in pts], marker="o", label=label)
        ax.set_title(title)
        ax.set_xlabel(key)
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
