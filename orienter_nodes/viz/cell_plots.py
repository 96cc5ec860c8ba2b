"""Plots of feeding runs: the Gantt chart of the stations, parts delivered over time, and
throughput against stations.

One panel per run (mode), one row per station; each visit is a bar from its start to its end
(s since the run started), labelled with the part id and coloured by the part's outcome, so the
pipeline (Rao 1993, Fig. 3.2: one part per station cycle) and where parts are rejected show at
a glance.
"""

from pathlib import Path

from matplotlib.figure import Figure

COLOURS = {'delivered': 'tab:green', 'rejected': 'tab:red'}
MAX_LABELS = 120
"""Runs with more visits than this get no part labels (they would overlap)."""


def plot_timeline(runs: dict, path) -> Path:
    """Write a PNG of ``runs``: {title: [(part id, station, start, end, outcome), ...]}."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    stations = {title: sorted({v[1] for v in visits}) or [0] for title, visits in runs.items()}
    heights = [1.0 + 0.6 * len(s) for s in stations.values()] or [1.0]
    fig = Figure(figsize=(10, 0.6 + sum(heights)))
    axes = fig.subplots(max(1, len(runs)), 1, squeeze=False,
                        gridspec_kw={'height_ratios': heights})[:, 0]
    for ax, (title, visits) in zip(axes, runs.items()):
        for part_id, station, start, end, outcome in visits:
            ax.barh(station, max(end - start, 1e-3), left=start, height=0.6,
                    color=COLOURS.get(outcome, 'tab:gray'), edgecolor='black', linewidth=0.4)
            if len(visits) <= MAX_LABELS:
                ax.text(start + 0.5 * (end - start), station, str(part_id), ha='center',
                        va='center', fontsize=6)
        ax.set_yticks(stations[title], [f'station {s}' for s in stations[title]])
        ax.invert_yaxis()
        ax.set_title(f'{title} (green: delivered, red: rejected)', fontsize=9)
    axes[-1].set_xlabel('time since the run started (s, wall clock)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def plot_throughput(series: dict, path) -> Path:
    """Write a PNG of parts per minute against stations: {label: [(stations, rate), ...]}."""
    def draw(ax):
        for label, points in series.items():
            if points:
                xs, ys = zip(*points)
                ax.plot(xs, ys, 'o-', label=label)
    return _line_plot(draw, 'stations', 'delivered parts per minute', any(series.values()),
                      path)


def plot_delivered(series: dict, path) -> Path:
    """Write a PNG of the parts delivered so far against time, one line per run:
    {label: [finish time of each delivered part (s since the run started)]}; the legend gives
    each run's mean rate (parts per minute of wall clock)."""
    def draw(ax):
        for label, times in series.items():
            times = sorted(times)
            if times:
                rate = 60.0 * len(times) / times[-1] if times[-1] > 0 else 0.0
                ax.step([0.0] + times, range(len(times) + 1), where='post',
                        label=f'{label}: {rate:.1f} parts/min')
    return _line_plot(draw, 'time since the run started (s, wall clock)', 'parts delivered',
                      any(series.values()), path)


def _line_plot(draw, xlabel: str, ylabel: str, legend: bool, path) -> Path:
    """One 6 x 4 in axes drawn by ``draw(ax)``, y from 0, grid, legend if any line: a PNG."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = Figure(figsize=(6, 4))
    ax = fig.subplots()
    draw(ax)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path
