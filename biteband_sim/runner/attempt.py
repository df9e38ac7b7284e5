"""An attempt's parameters and its record: the data the simulator takes and gives back."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from biteband_sim.control.cartesian import MotionLimits
from biteband_sim.control.ik import IKConfig
from biteband_sim.errors import ConfigError
from biteband_sim.perception.config import PerceptionConfig
from biteband_sim.primitives import PrimitiveConfig
from biteband_sim.primitives.types import Outcome
from biteband_sim.runner.physics_params import PhysicsParams


@dataclass(frozen=True)
class AttemptConfig:
    """Everything an attempt depends on besides food, action and seed.

    Attributes:
        control_hz: rate of state machine + IK in [Hz]; physics runs at 500 Hz.
        settle_s: simulated time the world settles before the first attempt in [s].
        aim_noise_m: std dev of the perceived item centre (xy) in [m] (ground-truth mode).
        axis_noise_rad: std dev of the perceived major-axis yaw in [rad] (ground-truth mode).
        ft_noise: add ATI Nano25-level noise to the F/T readings.
        max_sim_s: hard limit on one attempt's simulated time in [s].
        image_hz: rate of wrist images in a recording in [Hz].
        perception: how the item is perceived (default: the wrist camera).
        physics: the global physics parameters a calibration fits (``runner.physics_params``;
            the defaults are the physics as it was before they existed).
    """

    control_hz: float = 50.0
    settle_s: float = 0.3
    aim_noise_m: float = 0.002
    axis_noise_rad: float = 0.05
    ft_noise: bool = True
    max_sim_s: float = 40.0
    image_hz: float = 5.0
    primitive: PrimitiveConfig = field(default_factory=PrimitiveConfig)
    ik: IKConfig = field(default_factory=IKConfig)
    motion: MotionLimits = field(default_factory=MotionLimits)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    physics: PhysicsParams = field(default_factory=PhysicsParams)

    def __post_init__(self) -> None:
        if not 10.0 <= self.control_hz <= 250.0:
            raise ConfigError(f"control_hz must be in [10, 250], got {self.control_hz}")
        if self.aim_noise_m < 0 or self.axis_noise_rad < 0:
            raise ConfigError("aim_noise_m and axis_noise_rad must be >= 0")
        if not self.max_sim_s > 0 or self.settle_s < 0 or not self.image_hz > 0:
            raise ConfigError("max_sim_s and image_hz must be > 0, settle_s >= 0")

    def identity_dict(self) -> dict[str, object]:
        """``asdict(self)`` as a data set's manifest records it: ``physics`` only where it is
        not the default, so data sets collected before it existed keep their config hash."""
        out = asdict(self)
        if self.physics.is_default:
            del out["physics"]
        return out


@dataclass(frozen=True)
class AttemptRecord:
    """What one attempt produced (the CLI's JSON, plus the physical facts behind it).

    ``haptic``: the post hoc haptic features of the attempt's F/T trace, in
    ``primitives.haptics.HAPTIC_FEATURES`` order (units there); empty in a record built by
    code that predates them.
    """

    food: str
    action: str
    action_id: int
    seed: int
    attempt_index: int
    outcome: Outcome  # a string (its value) is accepted and converted
    reason: str
    tines_touched: int
    tines_pierced: int
    peak_force_n: float
    food_mass_kg: float
    hold_force_n: float
    sim_time_s: float
    wall_time_s: float
    physics_steps: int
    item_replaced: bool
    item_split: bool = False  # the item is split along a tine row (now or in an earlier attempt)
    background: str = "isolated"
    haptic: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "outcome", Outcome(self.outcome))
        object.__setattr__(self, "haptic", tuple(float(v) for v in self.haptic))

    def to_json_dict(self) -> dict[str, object]:
        """The record as JSON-ready values; the outcome as its string."""
        out = asdict(self)
        out["outcome"] = self.outcome.value
        return out


__all__ = ["AttemptConfig", "AttemptRecord"]
