"""One physical unit with --all-actions: the six attempts share the context."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from biteband_sim.dataset import attempts
from biteband_sim.dataset.attempts import NondeterministicContext, run_unit
from biteband_sim.dataset.units import WorkUnit

pytestmark = pytest.mark.slow  # runs physical attempts (all six actions of a unit)

UNIT = WorkUnit("apple", "isolated", 3, 2)


@pytest.fixture(scope="module")
def all_actions_unit() -> tuple[Any, list[Any]]:
    seen: list[Any] = []
    real = attempts._attempt_from_context

    def spy(unit: WorkUnit, action_id: int, config: Any) -> Any:
        out = real(unit, action_id, config)
        seen.append(out)
        return out

    mp = pytest.MonkeyPatch()
    mp.setattr(attempts, "_attempt_from_context", spy)
    try:
        from biteband_sim.runner.simulator import AttemptConfig

        result = run_unit(UNIT, AttemptConfig(), "h", all_actions=True)
    finally:
        mp.undo()
    return result, seen


def test_full_loss_of_the_logged_action_is_the_logged_loss(all_actions_unit: Any) -> None:
    result, seen = all_actions_unit
    row = result.row
    assert [rec.action_id for _, rec in seen] == list(range(6))
    assert row["action_id"] == UNIT.action_id and row["propensity"] == pytest.approx(1 / 6)
    logged = row["full_loss"][row["action_id"]]
    assert (math.isnan(logged) and math.isnan(row["loss"])) or logged == row["loss"]
    assert row["full_outcome"][row["action_id"]] == row["outcome"]
    assert row["full_outcome"] == [rec.outcome for _, rec in seen]


def test_the_six_attempts_start_from_identical_crops(all_actions_unit: Any) -> None:
    result, seen = all_actions_unit
    for ctx, _ in seen:
        assert np.array_equal(ctx.crop_rgb, seen[0][0].crop_rgb)
        assert np.array_equal(ctx.crop_depth_m, seen[0][0].crop_depth_m)
        assert tuple(ctx.box_px) == tuple(seen[0][0].box_px)
    assert np.array_equal(result.rgb, seen[0][0].crop_rgb)
    assert result.depth_mm.dtype == np.uint16 and result.rgb.shape == (144, 144, 3)


def test_a_context_that_differs_between_actions_is_an_error(monkeypatch: pytest.MonkeyPatch,
                                                           all_actions_unit: Any) -> None:
    _, seen = all_actions_unit

    def drifting(unit: WorkUnit, action_id: int, config: Any) -> Any:
        ctx, rec = seen[action_id]
        if action_id == 4:
            rgb = ctx.crop_rgb.copy()
            rgb[0, 0, 0] ^= 1
            ctx = type(ctx)(**{**ctx.__dict__, "crop_rgb": rgb})
        return ctx, rec

    monkeypatch.setattr(attempts, "_attempt_from_context", drifting)
    with pytest.raises(NondeterministicContext, match="TA-0"):
        run_unit(UNIT, None, "h", all_actions=True)
