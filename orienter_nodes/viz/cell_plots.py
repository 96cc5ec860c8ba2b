"""Gantt chart of a feeding run: each part's visits to the stations over time.

One row per station; each visit is a bar from its start to its end (s since the run started),
labelled with the part id and coloured by the part's outcome, so the pipeline (Rao 1993,
Fig. 3.2: one part per station cycle) and where parts are rejected show at a glance.
"""

from pathlib import Path

from matplotlib.figure import Figure

COLOURS = {'delivered': 'tab:green', 'rejected': 'tab:red'}


def plot_timeline(visits, path, title: str = 'cell timeline') -> Path:
    """Write a PNG of ``visits``: (part id, station, start, end, outcome) tuples."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    stations = sorted({v[1] for v in visits}) or [0]
    fig = Figure(figsize=(10, 1.0 + 0.6 * len(stations)))
    ax = fig.subplots()
    for part_id, station, start, end, outcome in visits:
        ax.barh(station, max(end - start, 1e-3), left=start, height=0.6,
                color=COLOURS.get(outcome, 'tab:gray'), edgecolor='black', linewidth=0.4)
        if len(visits) <= 120:
            ax.text(start + 0.5 * (end - start), station, str(part_id), ha='center',
                    va='center', fontsize=6)
    ax.set_yticks(stations, [f'station {s}' for s in stations])
    ax.invert_yaxis()
    ax.set_xlabel('time since the run started (s, wall clock)')
    ax.set_title(f'{title} (green: delivered, red: rejected)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path
