"""The swarm's animation (``out/swarm.gif``): one frame per round or a stated subsample, the
round number and the moves so far, and frames that show the run progressing."""

import random
from collections import Counter

from PIL import Image, ImageChops
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.animation import animation_figure, moves_so_far, swarm_animation
from orienter_nodes.swarm.goals import band_goal, default_goal, random_admissible_goal
from orienter_nodes.swarm.render import ordinal
from orienter_nodes.swarm.simulate import simulate


@pytest.fixture(scope='module')
def default_run():
    return simulate(list(default_goal()), record=True)


def _frames(path):
    with Image.open(path) as gif:
        frames = []
        for k in range(gif.n_frames):
            gif.seek(k)
            frames.append(gif.convert('RGB'))
        return frames


def test_moves_so_far_count_the_accepted_moves_of_every_round():
    rng = random.Random(12)
    for _ in range(20):
        result = simulate(random_admissible_goal(rng.randint(3, 30), rng), record=True)
        per_round = Counter(r for r, _ in result.accepted_moves)
        totals = moves_so_far(result.frames)
        assert len(totals) == result.rounds + 1 and totals[-1] == result.moves
        assert [b - a for a, b in zip(totals, totals[1:])] == \
            [per_round[r] for r in range(1, result.rounds + 1)]


def test_the_gif_has_one_frame_per_round_and_shows_the_run_progressing(default_run, tmp_path):
    movie = swarm_animation(default_run.frames, default_goal(), tmp_path / 'out' / 'swarm.gif')
    assert movie.step == 1 and movie.rounds == tuple(range(default_run.rounds + 1))
    assert 'one frame per round' in movie.description()
    frames = _frames(movie.path)
    assert len(frames) == default_run.rounds + 1
    assert ImageChops.difference(frames[0], frames[-1]).getbbox() is not None
    assert all(ImageChops.difference(a, b).getbbox() is not None       # the label changes
               for a, b in zip(frames, frames[1:]))


def test_each_frame_is_labelled_with_its_round_and_the_moves_so_far(default_run):
    fig, update, picks, _ = animation_figure(default_run.frames, default_goal())
    totals = moves_so_far(default_run.frames)
    for k in (0, 7, picks[-1]):
        update(k)
        texts = [t.get_text() for t in fig.texts]
        assert any(f'round {k:>2}/{default_run.rounds}' in t and
                   t.endswith(f'moves so far {totals[k]:>3}') for t in texts), texts


def test_a_long_run_is_subsampled_and_the_title_says_so(tmp_path):
    result = simulate(band_goal(40, random.Random(2)), record=True)
    assert result.rounds + 1 > 30
    movie = swarm_animation(result.frames, band_goal(40, random.Random(2)),
                            tmp_path / 'long.gif', max_frames=30)
    assert len(_frames(movie.path)) == len(movie.rounds) <= 30
    assert movie.rounds[0] == 0 and movie.rounds[-1] == result.rounds and movie.step > 1
    assert f'every {ordinal(movie.step)} round' in movie.description()
    fig, _, _, _ = animation_figure(result.frames, band_goal(40, random.Random(2)), 30)
    assert 'subsampled to' in fig._suptitle.get_text()


def test_bad_input_is_refused(tmp_path):
    with pytest.raises(InputError, match='no frames'):
        swarm_animation([], default_goal(), tmp_path / 'none.gif')
    with pytest.raises(InputError, match='fps'):
        swarm_animation([[(0, 0)]], [(0, 0)], tmp_path / 'none.gif', fps=0)
