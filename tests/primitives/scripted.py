"""Scripted observation sequences for driving the state machine without physics."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from biteband_sim.actions import ACTIONS, Action
from biteband_sim.primitives import (
    Command,
    MachineState,
    Observation,
    Phase,
    PrimitiveConfig,
    SkewerPlan,
    initial_state,
    plan_skewer,
    step,
)

DT_S = 0.01  # a 100 Hz control tick
VS_0 = ACTIONS[0]
ITEM_CENTER_M = np.array([0.55, 0.05, 0.0275])  # an apple slice 1.5 cm thick on a plate
ITEM_TOP_Z_M = 0.035
ITEM_YAW_RAD = 0.3
CONTACT_N = 3.0  # clearly above the default contact threshold (1.5 N)


def make_plan(action: Action = VS_0, config: PrimitiveConfig | None = None) -> SkewerPlan:
    config = config or PrimitiveConfig()
    return plan_skewer(action, ITEM_CENTER_M, ITEM_TOP_Z_M, ITEM_YAW_RAD, config)


def make_obs(
    plan: SkewerPlan,
    time_s: float,
    *,
    force_n: float | Sequence[float] = 0.0,
    torque_nm: Sequence[float] = (0.0, 0.0, 0.0),
    travel_m: float = 0.0,
    tool_pos_m: Sequence[float] | None = None,
    reached: bool = False,
    planning_error: str | None = None,
    touching: int = 0,
    pierced: int = 0,
    on_support: bool = True,
    on_fork: bool = False,
    left_plate: bool = False,
) -> Observation:
    """An observation; a scalar force is a push back along the tines (tool -z) of that size,
    and the tool sits ``travel_m`` past the approach start unless ``tool_pos_m`` is given."""
    if np.ndim(force_n) == 0:
        force = np.array([0.0, 0.0, -float(force_n)])  # type: ignore[arg-type]
    else:
        force = np.array(force_n, dtype=float)
    if tool_pos_m is None:
        pos = plan.approach_start_pos_m + travel_m * plan.approach_dir
    else:
        pos = np.array(tool_pos_m, dtype=float)
    return Observation(
        time_s=time_s,
        force_n=force,
        torque_nm=np.array(torque_nm, dtype=float),
        tool_pos_m=pos,
        target_reached=reached,
        planning_error=planning_error,
        tines_touched=touching,
        tines_pierced=pierced,
        item_on_support=on_support,
        item_on_fork=on_fork,
        item_left_plate=left_plate,
    )


CARRIED = dict(touching=4, pierced=4, on_fork=True, on_support=False)
SKEWERED = dict(touching=4, pierced=4, on_fork=True, on_support=True)


class Script:
    """Feeds observations one control tick apart and keeps every state and command."""

    def __init__(
        self, plan: SkewerPlan | None = None, config: PrimitiveConfig | None = None,
        start_s: float = 0.0,
    ) -> None:
        self.config = config or PrimitiveConfig()
        self.plan = plan or make_plan(config=self.config)
        self.time_s = start_s
        self.state: MachineState = initial_state(start_s)
        self.commands: list[Command] = []
        self.observations: list[Observation] = []

    @property
    def phase(self) -> Phase:
        return self.state.phase

    def tick(self, **obs_kwargs: object) -> Command:
        obs = make_obs(self.plan, self.time_s, **obs_kwargs)  # type: ignore[arg-type]
        return self.feed(obs)

    def feed(self, obs: Observation) -> Command:
        self.state, command = step(self.state, obs, self.plan, self.config)
        self.observations.append(obs)
        self.commands.append(command)
        self.time_s = round(self.time_s + DT_S, 9)
        return command

    def ticks(self, n: int, **obs_kwargs: object) -> Command:
        command = self.commands[-1] if self.commands else None
        for _ in range(n):
            command = self.tick(**obs_kwargs)
        assert command is not None
        return command

    def run_until_done(self, max_ticks: int = 5000, **obs_kwargs: object) -> Command:
        for _ in range(max_ticks):
            command = self.tick(**obs_kwargs)
            if command.done:
                return command
        raise AssertionError(f"not done after {max_ticks} ticks; phase {self.phase}")

    # Nominal path, one phase at a time; each asserts it arrived.
    def to_approach(self) -> Script:
        self.tick()  # first tick: no command issued yet
        self.tick(reached=True)
        assert self.phase is Phase.APPROACH, self.phase
        return self

    def to_descend(self) -> Script:
        self.to_approach().tick(reached=True)
        assert self.phase is Phase.DESCEND, self.phase
        return self

    def to_skewer(self, contact_travel_m: float = 0.01) -> Script:
        self.to_descend().ticks(
            self.config.contact_debounce_ticks, force_n=CONTACT_N, travel_m=contact_travel_m,
            touching=4,
        )
        assert self.phase is Phase.SKEWER, self.phase
        return self

    def to_lift(self) -> Script:
        self.to_skewer().ticks(
            self.config.skewer_debounce_ticks, force_n=self.plan.skewer_force_n + 1.0,
            travel_m=0.02, **SKEWERED,
        )
        assert self.phase is Phase.LIFT, self.phase
        return self

    def to_hold(self) -> Script:
        self.to_lift().ticks(10, force_n=0.5, **CARRIED)
        self.tick(force_n=0.5, reached=True, **CARRIED)
        assert self.phase is Phase.HOLD, self.phase
        return self
