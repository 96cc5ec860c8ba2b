"""The swarm's contact sheet: every round it claims, or which it skipped, a key and a title."""

import random

from matplotlib.colors import to_rgba
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.goals import default_goal
from orienter_nodes.swarm.render import (COLOURS, contact_sheet, contact_sheet_figure, MAX_PANELS,
                                         sheet_rounds)
from orienter_nodes.swarm.simulate import simulate


@pytest.fixture(scope='module')
def default_run():
    return simulate(list(default_goal()), record=True)


def _panel_titles(fig):
    return [ax.get_title() for ax in fig.axes if ax.get_title()]


def test_the_sheet_of_the_default_goal_shows_every_round_with_a_key_and_a_title(default_run):
    frames = default_run.frames
    assert len(frames) == default_run.rounds + 1 <= MAX_PANELS
    fig = contact_sheet_figure(frames, default_goal(), title='demo')
    assert _panel_titles(fig) == [f'round {k}' for k in range(len(frames))]
    title = fig._suptitle.get_text()
    assert title.startswith('demo: 12 modules') and f'all {len(frames)} frames shown' in title
    key = fig.legends[0]
    assert [t.get_text() for t in key.get_texts()] == [
        'goal cell, still empty', 'module, not yet on the goal', 'module on a goal cell',
        'module that moved in this round']
    assert [h.get_facecolor() for h in key.legend_handles] == [
        pytest.approx(to_rgba(COLOURS[c]))
        for c in ('goal', 'module', 'placed', 'moved')]


def test_a_long_run_says_which_rounds_it_skipped(default_run):
    frames = default_run.frames * 3                     # 114 frames, more than the panels
    fig = contact_sheet_figure(frames, default_goal(), max_panels=20)
    picks, step = sheet_rounds(len(frames), 20)
    assert _panel_titles(fig) == [f'round {k}' for k in picks]
    title = fig._suptitle.get_text()
    assert f'{len(picks)} of {len(frames)} frames shown' in title
    assert f'every {step}' in title and 'round and the last' in title and 'skipped' in title


@pytest.mark.parametrize('seed', range(5))
def test_the_rounds_shown_start_and_end_the_run_evenly_spaced_within_the_panels(seed):
    rng = random.Random(seed)
    for _ in range(40):
        count, panels = rng.randint(1, 400), rng.randint(2, 80)
        picks, step = sheet_rounds(count, panels)
        assert picks[0] == 0 and picks[-1] == count - 1 and len(picks) <= panels
        gaps = {b - a for a, b in zip(picks[:-2], picks[1:-1])}
        assert gaps <= {step} and all(0 < b - a <= step for a, b in zip(picks, picks[1:]))
        assert (step == 1) == (count <= panels)


def test_the_sheet_is_written_and_bad_requests_are_refused(tmp_path, default_run):
    path = contact_sheet(default_run.frames, default_goal(), tmp_path / 'sub' / 'sheet.png')
    assert path.read_bytes()[:4] == b'\x89PNG' and path.stat().st_size > 10_000
    with pytest.raises(InputError):
        contact_sheet([], default_goal(), tmp_path / 'none.png')
    with pytest.raises(InputError):
        sheet_rounds(10, 1)
