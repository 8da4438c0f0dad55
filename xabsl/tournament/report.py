"""The tournament report in `--out DIR`: results.json, three plots (matplotlib) and index.html.

Plots: B's goal difference per game (each seed's two games side by side), the distribution of
the goal difference with the mean and its interval, and B's possession per game. Every file is
written atomically; the HTML page refers to the plots by relative name, so the directory can be
moved or published as it is.
"""
from __future__ import annotations

import io
import json
from pathlib import Path

import jinja2

from xabsl.atomic import write_atomic

PLOTS = {"goal_difference": "goal_difference.png", "distribution": "distribution.png",
         "possession": "possession.png"}

_PAGE = jinja2.Template("""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>Tournament: {{ b.agent }} against {{ a.agent }}</title>
<style>body{font-family:sans-serif;max-width:60rem;margin:2rem auto;padding:0 1rem}
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.2rem .5rem;text-align:right}
th:first-child,td:first-child{text-align:left}img{max-width:100%}.worse{color:#b00}</style></head>
<body>
<h1>B = {{ b.agent }} against A = {{ a.agent }}</h1>
<p>A: <code>{{ a.behavior }}</code> (agent {{ a.agent }}, IC {{ a.ic_sha256[:12] }}),
B: <code>{{ b.behavior }}</code> (agent {{ b.agent }}, IC {{ b.ic_sha256[:12] }}).<br>
{{ s.games }} games on {{ s.pairs }} seeds ({{ seeds[0] }}&ndash;{{ seeds[-1] }}), sides swapped per seed;
{{ "full games" if full_game else seconds ~ " s per game" }}; profile {{ profile }};
revision {{ revision.commit[:12] if revision else "unknown" }}{{ " (with local changes)" if revision and revision.dirty }}.</p>
<h2>B's results, 95&nbsp;% bootstrap intervals over seed pairs</h2>
<table><tr><th>measure</th><th>mean</th><th>interval</th></tr>
{% for key, label in rows %}<tr><td>{{ label }}</td><td>{{ fmt(s[key].mean) }}</td>
<td>[{{ fmt(s[key].low) }}, {{ fmt(s[key].high) }}]</td></tr>
{% endfor %}</table>
{% if against %}<h2>Against the earlier result</h2>
<p class="{{ 'worse' if against.worse }}">Change of B's mean goal difference:
{{ fmt(against.goal_difference_change.mean) }} [{{ fmt(against.goal_difference_change.low) }},
{{ fmt(against.goal_difference_change.high) }}] ({{ "paired by seed" if against.paired else "unpaired" }}):
{{ "worse beyond the interval" if against.worse else "not worse" }}.</p>{% endif %}
<h2>Plots</h2>
{% for name, file in plots.items() %}<p><img src="{{ file }}" alt="{{ name }}"></p>{% endfor %}
<h2>Games</h2>
<table><tr><th>game</th><th>seed</th><th>blue</th><th>A</th><th>B</th><th>B&minus;A</th><th>B possession</th>
<th>penalties A/B</th><th>state hash</th></tr>
{% for g in games %}<tr><td>{{ g.game }}</td><td>{{ g.seed }}</td><td>{{ g.blue }}</td><td>{{ g.goals.A }}</td>
<td>{{ g.goals.B }}</td><td>{{ "%+d" % g.goal_difference }}</td><td>{{ "%.0f %%" % (100 * g.possession.B) }}</td>
<td>{{ g.penalties.A }}/{{ g.penalties.B }}</td><td><code>{{ g.state_hash[:12] }}</code></td></tr>
{% endfor %}</table>
</body></html>
""", autoescape=True)

_ROWS = [("goal_difference", "goal difference (B − A)"), ("win_rate", "B wins"), ("draw_rate", "draws"),
         ("loss_rate", "B loses"), ("goals_b", "goals of B"), ("goals_a", "goals of A"),
         ("possession_b", "possession of B")]


def _fmt(value) -> str:
    return "–" if value is None else f"{value:.2f}"


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, bbox_inches="tight")
    return buffer.getvalue()


def plots(result: dict) -> dict[str, bytes]:
    """The three plots as PNG bytes, by name."""
    import matplotlib
    matplotlib.use("Agg")   # no display: files only
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    games = result["games"]
    diff = [g["goal_difference"] for g in games]
    colors = ["tab:blue" if g["blue"] == "B" else "tab:red" for g in games]
    out = {}
    fig, ax = plt.subplots(figsize=(8, 3))
    ax.bar(range(len(games)), diff, color=colors)
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xlabel("game (two per seed; blue bar: B played blue)")
    ax.set_ylabel("goal difference B − A")
    ax.set_title("Goal difference per game")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    out["goal_difference"] = _png(fig)
    plt.close(fig)

    stats = result["statistics"]["goal_difference"]
    fig, ax = plt.subplots(figsize=(6, 3))
    low, high = min(diff + [0]) - 0.5, max(diff + [0]) + 1.5
    ax.hist(diff, bins=[x + 0.5 for x in range(int(low - 0.5), int(high))], color="tab:gray", rwidth=0.9)
    ax.axvline(stats["mean"], color="tab:green", label=f"mean {stats['mean']:+.2f}")
    ax.axvspan(stats["low"], stats["high"], color="tab:green", alpha=0.2, label="95 % interval")
    ax.set_xlabel("goal difference B − A")
    ax.set_ylabel("games")
    ax.set_title("Distribution of the goal difference")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    ax.legend()
    out["distribution"] = _png(fig)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 3))
    ax.bar(range(len(games)), [100 * g["possession"]["B"] for g in games], color=colors)
    ax.axhline(50, color="black", linewidth=0.8)
    ax.set_ylim(0, 100)
    ax.set_xlabel("game")
    ax.set_ylabel("possession of B (%)")
    ax.set_title("Possession per game (last touch while playing)")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    out["possession"] = _png(fig)
    plt.close(fig)
    return out


def html(result: dict) -> str:
    s = result["statistics"]
    return _PAGE.render(a=result["a"], b=result["b"], s=s, seeds=result["seeds"], full_game=result["full_game"],
                        seconds=result["seconds"], profile=result["profile"], revision=result["git_revision"],
                        rows=_ROWS, fmt=_fmt, against=result.get("against"), plots=PLOTS, games=result["games"])


def write_report(out: Path, result: dict) -> None:
    """results.json, the plots and index.html in `out` (created if missing)."""
    out.mkdir(parents=True, exist_ok=True)
    write_atomic(out / "results.json", json.dumps(result, indent=1) + "\n")
    for name, data in plots(result).items():
        write_atomic(out / PLOTS[name], data)
    write_atomic(out / "index.html", html(result))
