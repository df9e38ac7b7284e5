"""The six skewering strategies of the paper (Gordon et al. 2020, Fig. 1) as data.

A strategy is a fork pitch (VS, TV, TA) times a fork roll (0 or 90 deg relative to the food's
major axis). Ids and names, in this order, are used everywhere (CLI, data sets, learners):

    0 VS-0, 1 VS-90, 2 TV-0, 3 TV-90, 4 TA-0, 5 TA-90

Pitch values and force thresholds follow the Personal Robotics Lab's later feeding code
(VS 0 rad at 25 N, TV 0.5 rad at 20 N, TA 0.4 rad at 10 N): the tilt is the angle between the
tine axis and the world vertical, about the axis of the tine row, so the flat of the fork faces
up-and-back after a tilted skewer. TV keeps a vertical motion; TA moves along its own tines.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from biteband_sim.errors import ConfigError, InvalidChoice


class Pitch(enum.Enum):
    """Fork pitch family."""

    VS = "VS"  # vertical skewer: tines vertical, motion straight down
    TV = "TV"  # tilted vertical: tines tilted, motion still vertical
    TA = "TA"  # tilted angled: tines tilted, motion along the tine axis


@dataclass(frozen=True)
class Action:
    """One skewering strategy.

    Attributes:
        action_id: index in ``ACTIONS`` (0..5).
        pitch: pitch family.
        roll_deg: tine row relative to the food's major axis: 0 parallel, 90 perpendicular.
        tilt_rad: angle between the tine axis and the world vertical in [rad].
        skewer_force_n: tared force magnitude that ends the skewer phase in [N].
    """

    action_id: int
    pitch: Pitch
    roll_deg: int
    tilt_rad: float
    skewer_force_n: float

    def __post_init__(self) -> None:
        if self.roll_deg not in (0, 90):
            raise ConfigError(f"roll_deg must be 0 or 90, got {self.roll_deg}")
        if not 0.0 <= self.tilt_rad < 1.2:
            raise ConfigError(f"tilt_rad must be in [0, 1.2), got {self.tilt_rad}")
        if not self.skewer_force_n > 0.0:
            raise ConfigError(f"skewer_force_n must be > 0, got {self.skewer_force_n}")
        if self.pitch is Pitch.TA and not self.tilt_rad > 0.0:
            raise ConfigError(f"a TA action moves along tilted tines: tilt_rad must be in (0, 1.2), "
                              f"got {self.tilt_rad}")

    @property
    def name(self) -> str:
        return f"{self.pitch.value}-{self.roll_deg}"

    @property
    def moves_along_tines(self) -> bool:
        """True when the approach follows the tine axis (TA), False for a vertical motion."""
        return self.pitch is Pitch.TA


# Reference values from the lab's later feeding code (see module docstring).
VS_TILT_RAD = 0.0
VS_SKEWER_FORCE_N = 25.0
TV_TILT_RAD = 0.5
TV_SKEWER_FORCE_N = 20.0
TA_TILT_RAD = 0.4
TA_SKEWER_FORCE_N = 10.0

_PITCH_PARAMS: dict[Pitch, tuple[float, float]] = {
    Pitch.VS: (VS_TILT_RAD, VS_SKEWER_FORCE_N),
    Pitch.TV: (TV_TILT_RAD, TV_SKEWER_FORCE_N),
    Pitch.TA: (TA_TILT_RAD, TA_SKEWER_FORCE_N),
}

ACTIONS: tuple[Action, ...] = tuple(
    Action(2 * i + j, pitch, roll, *_PITCH_PARAMS[pitch])
    for i, pitch in enumerate(Pitch)
    for j, roll in enumerate((0, 90))
)
ACTION_NAMES: tuple[str, ...] = tuple(a.name for a in ACTIONS)
N_ACTIONS = len(ACTIONS)


def parse_action(text: str | int) -> Action:
    """Return the action named ``text`` (``"TA-90"``, case-insensitive) or with that id.

    Raises:
        InvalidChoice: naming every valid id and name.
    """
    key = str(text).strip()
    if key.isdigit() and int(key) < N_ACTIONS:
        return ACTIONS[int(key)]
    for action in ACTIONS:
        if action.name.lower() == key.lower():
            return action
    valid = [f"{a.action_id} {a.name}" for a in ACTIONS]
    raise InvalidChoice("action", text, valid)
