"""The layout every attempt recording opens in (a rerun blueprint, sent with the data).

Without a blueprint the viewer guesses a layout from the data it has loaded so far, and the guess
differs from one load to the next (plots were sometimes missing). This one is fixed:

    +--------------------------------+---------------------------------------+
    | 3D scene: arm, fork, food,     | force [N] + the strategy's threshold  |
    | plan path, set-point, camera   +---------------------------------------+
    | frustum with the RGB image     | torque [N m]                          |
    |                                +---------------------------------------+
    +---------------+----------------+ tabs: joints | tool | tines | hold    |
    | wrist RGB     | wrist depth    |       (| learner, online runs)       |
    +----------+----------+----------+---------------------------------------+
    | view+box | crop RGB | crop dep.| events log         | outcome record   |
    +----------+----------+----------+---------------------------------------+

Views whose entities a recording lacks (a ground-truth attempt has no perception images) stay
empty; nothing else moves.
"""

from __future__ import annotations

from collections.abc import Sequence

import rerun.blueprint as rrb

from biteband_sim.recording import entities as ent


# Where the 3D view's eye starts, from the point it looks at [m, world]: in front of the plate
# and to the side, above it, so the fork's approach and the item are seen beside the arm.
EYE_OFFSET_M = (0.30, -0.35, 0.28)


def _eye_on(look_at_m: Sequence[float]) -> rrb.EyeControls3D:
    target = [float(v) for v in look_at_m]
    eye = [t + o for t, o in zip(target, EYE_OFFSET_M, strict=True)]
    return rrb.EyeControls3D(position=eye, look_target=target, eye_up=(0.0, 0.0, 1.0))


def _series(origin: str, name: str) -> rrb.TimeSeriesView:
    return rrb.TimeSeriesView(origin=f"/{origin}", name=name, plot_legend=rrb.Corner2D.LeftTop)


def attempt_blueprint(extra_tabs: Sequence[rrb.View | rrb.Container] = (),
                      look_at_m: Sequence[float] | None = None) -> rrb.Blueprint:
    """The fixed layout of an attempt recording.

    Args:
        extra_tabs: more views for the tab group beside joints, tool, tines and hold.
        look_at_m: (3,) world point the 3D view starts looking at (the plate), from
            ``EYE_OFFSET_M`` away; None: the viewer frames the whole scene (the arm included,
            so the fork and food are small).
    """
    scene = rrb.Spatial3DView(
        origin=f"/{ent.WORLD}",
        # The depth image under the pinhole would be back-projected into a 230k point cloud.
        contents=["+ $origin/**", f"- /{ent.CAMERA_DEPTH}"],
        name="Scene (world frame, m)",
        eye_controls=None if look_at_m is None else _eye_on(look_at_m),
    )
    wrist = rrb.Horizontal(
        rrb.Spatial2DView(origin=f"/{ent.CAMERA_RGB}", name="Wrist RGB"),
        rrb.Spatial2DView(origin=f"/{ent.CAMERA_DEPTH}", name="Wrist depth"),
    )
    perception = rrb.Horizontal(
        rrb.Spatial2DView(origin=f"/{ent.PERCEPTION_VIEW}", name="Perceived view + box"),
        rrb.Spatial2DView(origin=f"/{ent.PERCEPTION_CROP_RGB}", name="Crop RGB"),
        rrb.Spatial2DView(origin=f"/{ent.PERCEPTION_CROP_DEPTH}", name="Crop depth"),
    )
    texts = rrb.Horizontal(
        rrb.TextLogView(origin="/", contents=[f"+ /{ent.EVENTS}/**", f"+ /{ent.LEARNER}/**"], name="Events"),
        rrb.TextDocumentView(origin=f"/{ent.OUTCOME}", name="Outcome"),
        column_shares=[3, 2],
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(scene, wrist, perception, row_shares=[5, 3, 2]),
            rrb.Vertical(
                _series(ent.WRENCH_FORCE, "Force [N] (tared, sensor frame)"),
                _series(ent.WRENCH_TORQUE, "Torque [N m] (tared, sensor frame)"),
                _tabs(extra_tabs),
                texts,
                row_shares=[3, 2, 3, 2],
            ),
            column_shares=[3, 2],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        # No timeline named: the blueprint comes first in the file, before any timed data, and a
        # named timeline the viewer has not seen yet raises a "Timeline not found" warning in
        # its notifications. The recording's one timeline (sim_time) is picked by the viewer.
        rrb.TimePanel(state="expanded"),
        auto_layout=False,
        auto_views=False,
    )


def _tabs(extra_tabs: Sequence[rrb.View | rrb.Container]) -> rrb.Tabs:
    """The tab group of the per-tick series: joints, tool, tines, hold, and any extra."""
    return rrb.Tabs(
        _series(ent.JOINTS, "Joints [rad]: measured, command"),
        rrb.Vertical(*(_series(f"{ent.TOOL}/{axis}", f"Tool {axis} [m]") for axis in "xyz"), name="Tool vs set-point"),
        rrb.Vertical(
            _series(f"{ent.TINES}/touching", "Tine touching (0/1)"),
            _series(f"{ent.TINES}/pierced", "Tine pierced (0/1)"),
            _series(f"{ent.TINES}/inside_mm", "Tine inside the item [mm]"),
            name="Tines",
        ),
        rrb.Vertical(
            _series(f"{ent.HOLD}/force", "Hold force and caps [N]"),
            _series(f"{ent.HOLD}/torque", "Hold torque and caps [N m]"),
            name="Hold",
        ),
        *extra_tabs,
    )
