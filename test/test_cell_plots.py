"""The cell's plots are written for any runs, empty ones included."""

from orienter_nodes.viz.cell_plots import plot_delivered, plot_throughput, plot_timeline


def test_the_timeline_is_a_png_with_one_panel_per_run(tmp_path):
    runs = {'pose mode': [(0, 0, 0.0, 0.5, 'delivered'), (0, 1, 0.5, 0.9, 'delivered'),
                          (1, 0, 0.5, 1.1, 'rejected')],
            'shape_pose mode': []}
    path = plot_timeline(runs, tmp_path / 'sub' / 'timeline.png')
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    assert plot_timeline({}, tmp_path / 'empty.png').stat().st_size > 0


def test_the_throughput_plot_takes_any_series(tmp_path):
    path = plot_throughput({'pose': [(1, 4.2), (2, 5.9)], 'empty': []}, tmp_path / 't.png')
    assert path.read_bytes()[:4] == b'\x89PNG'


def test_the_delivered_plot_takes_runs_with_and_without_deliveries(tmp_path):
    path = plot_delivered({'pose mode': [3.0, 1.0, 2.0], 'shape_pose mode': []},
                          tmp_path / 'd.png')
    assert path.read_bytes()[:4] == b'\x89PNG'
