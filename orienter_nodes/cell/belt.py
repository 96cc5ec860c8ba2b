"""The belt B of Rao 1993, Fig. 3.2: random parts from a mix, carried from station to station.

Parts arrive as a Poisson stream (exponential gaps of mean ``1 / arrival_rate`` seconds of
simulated time), each drawn from the mix with its weight, at a uniformly random orientation and
with its centroid at a uniformly random offset (up to ``position_spread`` metres in x and y)
from the sensing spot.  The belt then carries the part to each station in turn: a hand-over
moves the part by the station's offset and keeps its orientation and its offset from the station
centre, so what the previous station left is what the next one gets (Rao 1993, Sec. 3.1,
Fig. 3.2: the grippers of the pipeline see the part as the belt delivers it).
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.transforms import centred_pose

SENSING_SPOT = -1
"""Station index of the sensing spot in front of the first station."""


@dataclass(frozen=True)
class Arrival:
    """One part put on the belt: its id, the true part and pose (ground truth), and when."""

    part_id: int
    name: str
    outline: np.ndarray
    pose: tuple[float, float, float]
    time: float                      # s of simulated time since the belt started


@dataclass(frozen=True)
class BeltLayout:
    """Where the sensing spot and the stations are: world centres (x, y), metres."""

    sensing_spot: tuple[float, float] = (0.0, 0.0)
    stations: tuple[tuple[float, float], ...] = ((0.0, 0.0),)

    def centre(self, station: int) -> tuple[float, float]:
        """Centre of a station (``SENSING_SPOT`` for the sensor)."""
        if station == SENSING_SPOT:
            return self.sensing_spot
        if not 0 <= station < len(self.stations):
            raise InputError(f'no station {station}: the belt has {len(self.stations)} '
                             f'station(s), 0..{len(self.stations) - 1} (or {SENSING_SPOT}, the '
                             'sensing spot)')
        return self.stations[station]


def in_line(stations: int, pitch: float = 0.2) -> BeltLayout:
    """The sensing spot at the origin and ``stations`` stations every ``pitch`` m along x."""
    return BeltLayout((0.0, 0.0), tuple((pitch * (k + 1), 0.0) for k in range(stations)))


def handover(pose, from_station: int, to_station: int, layout: BeltLayout):
    """The pose a part has at ``to_station`` when it left ``from_station`` in ``pose``.

    The belt translates: the orientation and the offset from the station centre are kept.
    """
    (x0, y0), (x1, y1) = layout.centre(from_station), layout.centre(to_station)
    x, y, psi = (float(v) for v in pose)
    if not all(math.isfinite(v) for v in (x, y, psi)):
        raise InputError(f'the pose must be finite; got {tuple(pose)!r}')
    return x - x0 + x1, y - y0 + y1, psi


class Belt:
    """Draws arrivals from a weighted mix of part outlines (seeded, reproducible)."""

    def __init__(self, mix: dict[str, np.ndarray], weights=None, *, arrival_rate: float = 1.0,
                 position_spread: float = 0.0, layout: BeltLayout = BeltLayout(),
                 seed: int = 0) -> None:
        if not mix:
            raise InputError('the belt needs at least one part in its mix')
        weights = np.ones(len(mix)) if weights is None or len(weights) == 0 else \
            np.asarray(weights, dtype=float)
        if len(weights) != len(mix) or not np.all(np.isfinite(weights)) \
                or np.any(weights < 0) or weights.sum() <= 0:
            raise InputError(f'the mix has {len(mix)} part(s): give as many non-negative '
                             f'weights, not all zero; got {list(weights)}')
        if not (math.isfinite(arrival_rate) and arrival_rate > 0):
            raise InputError(f'the arrival rate must be positive (parts/s); got {arrival_rate!r}')
        if not (math.isfinite(position_spread) and position_spread >= 0):
            raise InputError(f'the position spread must be >= 0 m; got {position_spread!r}')
        self.names = list(mix)
        self.outlines = {n: np.asarray(o, dtype=float) for n, o in mix.items()}
        self.p = weights / weights.sum()
        self.arrival_rate = float(arrival_rate)
        self.position_spread = float(position_spread)
        self.layout = layout
        self.rng = np.random.default_rng(seed)
        self.clock = 0.0
        self.count = 0

    def draw(self) -> Arrival:
        """The next part on the belt, at the sensing spot."""
        self.clock += float(self.rng.exponential(1.0 / self.arrival_rate))
        name = self.names[int(self.rng.choice(len(self.names), p=self.p))]
        outline = self.outlines[name]
        x, y, psi = centred_pose(outline, float(self.rng.uniform(0.0, 2 * math.pi)))
        dx, dy = self.rng.uniform(-self.position_spread, self.position_spread, 2)
        cx, cy = self.layout.centre(SENSING_SPOT)
        arrival = Arrival(self.count, name, outline, (x + cx + dx, y + cy + dy, psi), self.clock)
        self.count += 1
        return arrival
