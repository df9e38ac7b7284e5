"""The skewer contact model: puncture, insertion drag, hold/slip and tear-out of fork tines.

MuJoCo has no puncture, so tines and food interact in two regimes:

* **Outside** (not pierced): ordinary MuJoCo contacts between the tine geoms and the item's
  convex parts. A tine pierces when the axial component of its contact force (along the tine)
  exceeds the material's ``puncture_force_n``. The strategy's force threshold caps the push, so
  an item whose skin needs more than the cap divided by the number of tines touching resists.
* **Inside** (pierced): the tine's collision with the item is switched off (its bit is cleared
  from the item's conaffinity) and the tine acts on the item through the channel it cut, a line
  fixed in the item frame (entry point ``e``, direction ``u``). While any tine is inside, a weld
  constraint ties the item to the fork (``physics/hold.py``); it yields where the load exceeds
  what the flesh around the inserted lengths ``L`` can carry:
  - along the tines: ``grip_n_per_m * L + friction_steel * |F_lateral|`` (the flesh's grip plus
    Coulomb friction of the flesh pressed against the tines), plus ``cutting_force_n`` per tine
    whose tip moves deeper through flesh: the tines slide (insertion drag, pull-out);
  - across the tines: ``tear_n_per_m * L + skin_tear_force_n`` per tine: the flesh tears and the
    channels follow the tines (a slot);
  - tilting and spinning: the same bearing strength times the inserted lengths' and the tine
    row's lever arms; moments are taken about the middle of the channels, so an item pierced
    off its centre of mass pries at the tines with its weight's lever, and the bearing couple
    that carries a moment about the tine row presses the flesh on the tines and adds Coulomb
    friction along them (an off-centre item jams like a drawer loaded off its axis).
  The weld's force acts on the fork, so it reaches the F/T sensor. A tine leaves the item when
  it is pulled back behind its entry point or when its inserted segment no longer lies inside the
  item (torn out sideways, or through and out of a thin item).
* **Splitting** of brittle items: the tapered tips driven in wedge the item open across the
  tine row's plane; past the item's fracture load it splits and what holds the tines drops.
"""

from __future__ import annotations

import mujoco
import numpy as np

from biteband_sim.foods.base import FoodItem
from biteband_sim.physics.hold import SKEWER_WELD, WeldHold
from biteband_sim.physics.hold_kernel import (
    KEEP_ACROSS, KEEP_ALONG, N_OUT, TEARS, TORQUE, TORQUE_CAPS, hold_load)
from biteband_sim.physics.skewer_kernel import RELEASED, channel_geometry
from biteband_sim.scene import collision
from biteband_sim.scene.background import in_dome, in_leaf_frame
from biteband_sim.scene.compose import SceneNames
from biteband_sim.scene.fork import (
    TINE_LENGTH_M,
    TINE_THICKNESS_M,
    TINE_TIP_LENGTH_M,
    TINE_TIP_SIZE_M,
    tine_tips_in_fork_m,
)

# The fork is only checked for contacts with the item when the tool is this close to it.
NEAR_DISTANCE_M = 0.08
# Depth of the tip past the skin when it gives way [m] (the tip's taper length is 5 mm).
PUNCTURE_DEPTH_M = 0.0005
# A released tine collides with the item again once it overlaps it by no more than this [m].
GHOST_CLEAR_M = 0.001
# A tip pierces only if the item's flesh lies this far ahead of it along the tine [m].
PIERCE_LOOKAHEAD_M = 0.002
# The skin fails when the push on a tip, averaged over the tissue's response time, exceeds its
# puncture force: a first-order low-pass of the axial contact force with this time constant
# [s]. Fruit tissue under a probe relaxes over tens of milliseconds (the short time constants of
# its viscoelastic relaxation, Mohsenin 1986 ch. 6); 30 ms is a modelling choice in that range.
# The contacts here are rigid, so an impact spike of a few milliseconds would otherwise pierce
# what a sustained push of the same size does not.
# The force-threshold controller watches the F/T signal through a filter of the same time
# constant (``control.force_guard.FT_FILTER_TIME_S``), so both compare like with like: which comes
# first, the skin giving way under its share of the push or the arm stopping at the threshold,
# is decided by how the push is shared among the tines.
SKIN_RESPONSE_TIME_S = 0.030
# Flesh indents under a tip before its skin fails: by about its failure strain (~0.3 for fruit
# and vegetable tissue in compression, Mohsenin 1986 ch. 6) times the ~1.5 mm tip [m]. The
# contacts here are rigid, so a tine that touches first would otherwise carry the whole push;
# with compliant flesh every tine whose tip is within this depth of the surface is pressing
# too, and the push is shared among them (``_shared_push``). An item that bridges a gap (a pepper
# strip on its edges) also bends under the first tine: ``FoodItem.arch_give_m`` adds to this.
INDENT_AT_PUNCTURE_M = 0.0005
# A tine pulled back this far behind its entry point has left the item [m].
EXIT_MARGIN_M = 0.0002
# Tine tip as a wedge: half-thickness 0.75 mm tapering to 0.2 mm over its 5 mm length.
WEDGE_TAN = (0.5 * TINE_THICKNESS_M - 0.5 * TINE_TIP_SIZE_M) / TINE_TIP_LENGTH_M
# A slot torn sideways through the flesh stops closing on a tine once it is this wide: the shank
# width [m]. The flesh then presses only on the half of the shank's perimeter that leads the
# tear (the side the tine pushes against); the trailing half faces the open slot, and what is
# left is the flesh's friction on the leading side only. 0.15: raised to 0.5 for cantaloupe's TV
# cells, and taken back when the cross-validated likelihood over foods judged it (-6.2 at 5
# attempts a cell, -2.5 at 10; docs/validation.md, "The refit at 10 attempts a cell").
SLOT_OPEN_M = 0.002
SLOT_GRIP_FRACTION = 0.15
# After a brittle split, what is left of grip, skin and tear strength: two loose halves only
# rub on the tines (an estimate: Coulomb friction of the halves' own weight, ~15 %).
SPLIT_HOLD_FRACTION = 0.15
# A moment M about an axis across a pin of length L embedded in an elastic foundation is carried
# by bearing pressure that grows linearly from the pin's middle, p(s) = 12 M s / L^3; the
# pressure's absolute integral, the normal force that friction acts on, is 3 M / L.
BEARING_COUPLE_FACTOR = 3.0
# A tine deeper than its own length plus this has left the channel model's validity [m].
MAX_DEPTH_M = TINE_LENGTH_M + 0.02


class _Planes:
    """Face planes of the item's convex parts in the item frame: inside iff n.p <= d for all.

    The parts' planes are stacked into one matrix, so that a query is one matrix-vector product
    per point, with per-part reductions over row slices (each row's product is computed as it
    would be for its part alone: the results are the same to the bit).
    """

    def __init__(self, normals: tuple[np.ndarray, ...], offsets: tuple[np.ndarray, ...]) -> None:
        self.normals = normals  # per part (f, 3)
        self.offsets = offsets  # per part (f,)
        self._n = np.ascontiguousarray(np.vstack(normals))
        self._d = np.concatenate(offsets)
        self._d_tol = self._d + 1e-9
        self._starts = np.cumsum([0] + [len(d) for d in offsets[:-1]])

    def contains(self, p: np.ndarray) -> bool:
        inside = self._n @ p <= self._d_tol
        return bool(np.logical_and.reduceat(inside, self._starts).any())

    def clip(self, p0: np.ndarray, p1: np.ndarray) -> tuple[float, float, float]:
        """Part of the segment p0 -> p1 inside the item (Cyrus-Beck clipping).

        Returns (t_first, t_last, inside_fraction): the first and last segment parameters
        inside any part and the summed fraction of the segment inside (parts do not overlap).
        inside_fraction is 0 when the segment misses the item.
        """
        denom = self._n @ (p1 - p0)
        num = self._d - self._n @ p0
        entering = denom < -1e-12
        leaving = denom > 1e-12
        crossing = entering | leaving
        ratio = np.divide(num, denom, out=np.zeros_like(num), where=crossing)
        starts = self._starts
        t0 = np.maximum(np.maximum.reduceat(np.where(entering, ratio, -np.inf), starts), 0.0)
        t1 = np.minimum(np.minimum.reduceat(np.where(leaving, ratio, np.inf), starts), 1.0)
        outside = np.logical_or.reduceat(~crossing & (num < 0.0), starts)
        first, last, total = 1.0, 0.0, 0.0
        for a, b in zip(t0[~outside].tolist(), t1[~outside].tolist()):
            if b > a:  # in part order, as a sum of Python floats
                first, last, total = min(first, a), max(last, b), total + (b - a)
        return first, last, total


def _planes(item: FoodItem) -> _Planes:
    normals, offsets = [], []
    for part in item.parts:
        v = part.vertices_m[part.faces]
        n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        normals.append(n)
        offsets.append(np.einsum("ij,ij->i", n, v[:, 0]))
    return _Planes(tuple(normals), tuple(offsets))


class SkewerModel:
    """Per-tine puncture state and the forces inserted tines exert; one instance per scene."""

    def __init__(self, model: mujoco.MjModel, names: SceneNames, item: FoodItem) -> None:
        self.model = model
        self.material = item.material
        self._planes = _planes(item)
        self._init_ids(model, names)
        self._init_tine_state(model, item)
        self._init_soft_supports(model, names, item)
        self.split = False  # the item has split along the tine row (brittle fracture)
        self._hold_scale = 1.0
        self._hold_out = np.zeros(N_OUT)  # hold_load's result, reused every step
        self._split_force_n: float | None = None
        self._status = np.zeros(collision.N_TINES, dtype=np.int64)
        self._init_face_tables()
        self._init_pair_table(model)

    def _init_ids(self, model: mujoco.MjModel, names: SceneNames) -> None:
        """Ids of the bodies, site and geoms the model reads, by name."""
        self._food = model.body(names.food_body).id
        self._fork = model.body(names.fork_body).id
        self._tool_site = model.site(names.tool_site).id
        self._food_geoms = np.array([model.geom(g).id for g in names.food_geoms])
        self._tine_of_geom = {model.geom(g).id: i for i, tine in enumerate(names.tine_geoms)
                              for g in tine}
        self._food_geom_set = set(int(g) for g in self._food_geoms)
        self._base_conaffinity = model.geom_conaffinity[self._food_geoms].copy()

    def _init_tine_state(self, model: mujoco.MjModel, item: FoodItem) -> None:
        """Per-tine state (nothing touched or inserted) and the weld that holds the item."""
        n = collision.N_TINES
        # Tine geometry in the fork-body frame: tips and the axis (+z).
        self._tips_fork = tine_tips_in_fork_m()
        self.inserted = np.zeros(n, dtype=bool)
        self.touching = np.zeros(n, dtype=bool)
        self.ever_touched = np.zeros(n, dtype=bool)
        self.entry_food = np.zeros((n, 3))
        self.axis_food = np.zeros((n, 3))
        self.depth_m = np.zeros(n)
        self.inside_m = np.zeros(n)  # inserted length inside the item, per tine
        self._tip_in = np.zeros(n, dtype=np.int64)
        self.tear_events = 0
        food_dof = int(model.jnt_dofadr[model.body_jntadr[self._food]])
        self._weld = WeldHold(model, model.equality(SKEWER_WELD).id, self._fork, self._food,
                              food_dof)
        self.slot_m = 0.0  # how far the tines have torn sideways through the flesh [m]
        self._any_touching = False
        self._n_inserted = 0
        self._ghost = np.zeros(n, dtype=bool)  # released, collision not yet restored
        self._any_ghost = False  # self._ghost.any(), kept as a flag: read every step
        self._push_n = np.zeros(n)  # low-passed axial push on each touching tip [N]
        self._push_gain = min(1.0, float(model.opt.timestep) / SKIN_RESPONSE_TIME_S)
        self._any_push = False
        self._force_buf = np.empty(6)
        self._item = item
        # Tips within this depth of the surface press too: the tip's indentation, plus what an
        # arched item's crown gives under a tine (foods/arch.py).
        self._share_depth_m = INDENT_AT_PUNCTURE_M + item.arch_give_m

    def _init_soft_supports(self, model: mujoco.MjModel, names: SceneNames,
                            item: FoodItem) -> None:
        """A leaf lying on supports that give (the lettuce bed's leaves, ellipsoids): pressed onto
        them it is punched through as over a punch test's die (``_over_soft_support``).

        Raises:
            ValueError: a soft support that is not an ellipsoid.
        """
        self._soft_supports: list[int] = []
        if item.sheet:
            for g in names.soft_support_geoms:
                gid = model.geom(g).id
                if model.geom_type[gid] != mujoco.mjtGeom.mjGEOM_ELLIPSOID:
                    raise ValueError(f"soft support {g} must be an ellipsoid")
                self._soft_supports.append(gid)

    def _init_face_tables(self) -> None:
        """The item's face planes as padded arrays (part, face) for the compiled kernels."""
        n_parts = len(self._planes.normals)
        max_faces = max(len(p) for p in self._planes.offsets)
        self._normals = np.zeros((n_parts, max_faces, 3))
        self._offsets = np.zeros((n_parts, max_faces))
        self._n_faces = np.array([len(p) for p in self._planes.offsets], dtype=np.int64)
        for i, (nrm, off) in enumerate(zip(self._planes.normals, self._planes.offsets)):
            self._normals[i, :len(off)] = nrm
            self._offsets[i, :len(off)] = off

    def _init_pair_table(self, model: mujoco.MjModel) -> None:
        """The contact scan's table: (geom 1, geom 2) -> the tine of a food-tine pair, else -1."""
        tine_index = np.full(model.ngeom, -1, dtype=np.int64)
        for gid, tine in self._tine_of_geom.items():
            tine_index[gid] = tine
        is_food = np.zeros(model.ngeom, dtype=bool)
        is_food[self._food_geoms] = True
        table = np.where(is_food[:, None], tine_index[None, :],
                         np.where(is_food[None, :], tine_index[:, None], -1))
        self._pair_tine_table = np.ascontiguousarray(table, dtype=np.int64)  # for physics/hot_loop
        # Nested Python lists: a contact scan of a few contacts reads them faster than numpy.
        self._pair_tine: list[list[int]] = table.tolist()

    # -- queries -----------------------------------------------------------------------------
    @property
    def tines_pierced(self) -> int:
        return self._n_inserted  # kept equal to the count of ``inserted``

    @property
    def tines_touching(self) -> int:
        return int(np.count_nonzero(self.touching | self.inserted))

    @property
    def tines_touched(self) -> int:
        """Distinct tines that have touched the item since ``reset_contacts`` (0..4)."""
        return int(np.count_nonzero(self.ever_touched | self.inserted))

    @property
    def last_hold_load(self) -> np.ndarray | None:
        """The hold's last evaluation (``physics.hold_kernel``'s output layout: loads, caps,
        shares kept), a copy; None while no tine is inside the item. Read-only: for recordings."""
        return self._hold_out.copy() if self._n_inserted else None

    def reset_contacts(self) -> None:
        """Forget touches (call at the start of an attempt; the puncture state persists)."""
        self.ever_touched[:] = self.inserted

    # -- the per-step model ------------------------------------------------------------------
    def is_idle(self, data: mujoco.MjData) -> bool:
        """No tine is inside the item and the fork is too far from it to touch it.

        While idle, ``apply`` does nothing, so a caller may step the physics in bulk.
        """
        if self._n_inserted:
            return False
        tool = data.site_xpos[self._tool_site]
        food = data.xpos[self._food]
        dx, dy, dz = tool[0] - food[0], tool[1] - food[1], tool[2] - food[2]
        return dx * dx + dy * dy + dz * dz > NEAR_DISTANCE_M**2

    def apply(self, data: mujoco.MjData) -> None:
        """Update tine states from the last step's contacts and let the hold yield where the
        last step's load exceeded what the flesh carries."""
        if self.is_idle(data):
            if self._any_touching:
                self.touching[:] = False
                self._any_touching = False
            if self._any_ghost:
                self._restore_clear_ghosts(data, far=True)
            return
        if self._any_ghost:
            self._restore_clear_ghosts(data, far=False)
        self._detect_punctures(data)
        if self._n_inserted:
            self._update_hold(data)

    def _update_hold(self, data: mujoco.MjData) -> None:
        R_fork = data.xmat[self._fork].reshape(3, 3)
        R_food = data.xmat[self._food].reshape(3, 3)
        released = channel_geometry(
            self.inserted, self.entry_food, self.axis_food, self._tips_fork,
            data.xpos[self._fork], R_fork, data.xpos[self._food], R_food,
            self._normals, self._offsets, self._n_faces, MAX_DEPTH_M, EXIT_MARGIN_M,
            self.depth_m, self.inside_m, self._tip_in, self._status)
        if released:
            for tine in np.flatnonzero(self._status == RELEASED):
                self._release(data, int(tine))
            if not self._n_inserted:
                return
        self._yield_hold(data)

    def _yield_hold(self, data: mujoco.MjData) -> None:
        """Compare the weld's load with what the flesh carries; past a cap the flesh gives way:
        the weld's rest pose moves toward the item's actual pose by the share of the elastic
        offset that the excess carries (the constraint force is proportional to its offset), so
        the load falls back to the cap while the tines slide, tear or turn."""
        force, torque_origin = self._weld.wrench_on_item(data)
        R_fork = data.xmat[self._fork].reshape(3, 3)
        origin = R_fork.T @ (data.xpos[self._food] - data.xpos[self._fork])
        lateral = float(np.hypot(force[0], force[1]))
        axial = float(force[2])
        mat, scale = self.material, self._hold_scale
        # A tine that has torn sideways through more than its own width lies in a slot that the
        # flesh no longer closes on: its grip falls to the residual of loose flesh. A punctured
        # skin clamps the shank: Coulomb friction of its ring, bounded by its tear strength.
        torn = min(1.0, self.slot_m / SLOT_OPEN_M)
        grip_per_m = mat.grip_n_per_m * scale * (1.0 - (1.0 - SLOT_GRIP_FRACTION) * torn)
        ring = mat.friction_steel * mat.skin_tear_force_n * scale
        out = self._hold_out
        hold_load(self.inserted, self.inside_m, self.depth_m, self._tip_in, self._tips_fork,
                  origin, force, torque_origin, lateral, grip_per_m, ring, mat.tear_n_per_m,
                  mat.skin_tear_force_n, scale, mat.cutting_force_n, mat.friction_steel,
                  TINE_THICKNESS_M, BEARING_COUPLE_FACTOR, out)
        keep_across, keep_along = float(out[KEEP_ACROSS]), float(out[KEEP_ALONG])
        if out[TEARS]:
            self.tear_events += 1
        if keep_across < 1.0 or keep_along < 1.0:
            move = self._weld.give_way(data, np.array((keep_across, keep_across, keep_along)))
            if keep_across < 1.0:
                self.slot_m += float(np.hypot(move[0], move[1]))
                self._follow_tines(data)
        if self._weld.turn_to(data, out[TORQUE], tuple(out[TORQUE_CAPS].tolist())):
            self._follow_tines(data)
        self._check_split(axial, float(force[1]))

    def _check_split(self, axial_n: float, across_row_n: float) -> None:
        """Brittle items: the tapered tips driven in wedge the item open across the row plane."""
        if self._split_force_n is None or self.split or self._n_inserted < 2:
            return
        driving = axial_n > 0.0 and bool(self._tip_in[self.inserted].any())
        push = axial_n if driving else 0.0
        opening = push / (2.0 * (WEDGE_TAN + self.material.friction_steel)) + abs(across_row_n)
        if opening > self._split_force_n:
            self._split()

    def _follow_tines(self, data: mujoco.MjData) -> None:
        """After the flesh gave way sideways or turned, the channels run where the tines are."""
        R_fork = data.xmat[self._fork].reshape(3, 3)
        R_food = data.xmat[self._food].reshape(3, 3)
        tips = data.xpos[self._fork] + self._tips_fork @ R_fork.T
        axis_item = R_food.T @ R_fork[:, 2]
        for tine in np.flatnonzero(self.inserted):
            tip_item = R_food.T @ (tips[tine] - data.xpos[self._food])
            self.axis_food[tine] = axis_item
            self.entry_food[tine] = tip_item - self.depth_m[tine] * axis_item

    def _detect_punctures(self, data: mujoco.MjData) -> None:
        if self._any_touching:
            self.touching[:] = False
            self._any_touching = False
        ncon = data.ncon
        hits: list[tuple[int, int]] = []
        if ncon:
            table = self._pair_tine
            for k, (g1, g2) in enumerate(data.contact.geom[:ncon].tolist()):
                tine = table[g1][g2]
                if tine >= 0:
                    hits.append((k, tine))
        if not hits:
            if self._any_push:
                self._push_n[:] = 0.0
                self._any_push = False
            return
        R_fork = data.xmat[self._fork].reshape(3, 3)
        axis_world = R_fork[:, 2]
        axial = np.zeros(collision.N_TINES)
        frames = data.contact.frame
        for k, tine in hits:
            if self.inserted[tine]:
                continue
            self.touching[tine] = True
            self._any_touching = True
            mujoco.mj_contactForce(self.model, data, k, self._force_buf)
            f_world = frames[k].reshape(3, 3).T @ self._force_buf[:3]
            axial[tine] += float(f_world @ axis_world)  # net, signed: contacts may oppose
        self.ever_touched |= self.touching
        shared = self._shared_push(data, axial)
        # The skin fails under the push averaged over its response time (SKIN_RESPONSE_TIME_S);
        # a tip that stops touching starts again from zero.
        push = np.where(self.touching, self._push_n + self._push_gain * (shared - self._push_n),
                        0.0)
        self._push_n[:] = push  # in place: the compiled twin holds a pointer to it
        self._any_push = bool(self.touching.any())
        pierced = np.flatnonzero(push > self.material.puncture_force_n)
        if pierced.size:
            R_food = data.xmat[self._food].reshape(3, 3)
            food_pos = data.xpos[self._food]
            tips_world = data.xpos[self._fork] + self._tips_fork @ R_fork.T
            for tine in pierced:
                # Only a push that drives the tip into the item pierces it; a tip pressing on
                # an edge or corner with the flesh beside rather than ahead of it slides off.
                ahead_world = tips_world[tine] + PIERCE_LOOKAHEAD_M * axis_world
                ahead = R_food.T @ (ahead_world - food_pos)
                if not self._planes.contains(ahead) and not (
                        self._soft_supports and self._over_soft_support(
                            data, R_food.T @ (tips_world[tine] - food_pos), ahead, ahead_world)):
                    continue
                self._pierce(data, int(tine), R_food, food_pos, axis_world, tips_world[tine],
                             R_fork[:, 0])

    def _over_soft_support(self, data: mujoco.MjData, tip_item: np.ndarray,
                           ahead_item: np.ndarray, ahead_world: np.ndarray) -> bool:
        """A sheet pressed onto a support that gives: the tine's path ahead crosses the sheet
        and ends in the support. A leaf's punch strength is measured over a die's hole (the
        punch pushes the lamina into it and shears it round the punch's edge); a bed of leaves
        yields under the tip in the same way, where the hard plate does not."""
        if self._planes.clip(tip_item, ahead_item)[2] <= 0.0:
            return False  # the tip is beside the sheet, not over it
        for g in self._soft_supports:
            a, b, c = self.model.geom_size[g].tolist()
            if in_dome(in_leaf_frame(data.geom_xmat[g], data.geom_xpos[g], ahead_world),
                       (a, b, c)):
                return True
        return False

    def _shared_push(self, data: mujoco.MjData, axial: np.ndarray) -> np.ndarray:
        """Per-tine push with the touching tines' total shared among every tine pressing the
        flesh: those touching and those whose tips lie within INDENT_AT_PUNCTURE_M of it (plus
        an arched item's give, ``FoodItem.arch_give_m``)."""
        touching = self.touching.tolist()
        inserted = self.inserted.tolist()
        total = 0.0  # summed in tine order, as numpy sums four values
        for tine in range(collision.N_TINES):
            if touching[tine]:
                total += abs(float(axial[tine]))
        n_pressing = sum(touching)
        candidates = [t for t in range(collision.N_TINES) if not (touching[t] or inserted[t])]
        if candidates:
            R_fork = data.xmat[self._fork].reshape(3, 3)
            R_food = data.xmat[self._food].reshape(3, 3)
            w_item = R_food.T @ R_fork[:, 2]
            tips = data.xpos[self._fork] + self._tips_fork @ R_fork.T
            for tine in candidates:
                tip = R_food.T @ (tips[tine] - data.xpos[self._food])
                if self._planes.clip(tip, tip + self._share_depth_m * w_item)[2] > 0.0:
                    n_pressing += 1
        share = total / max(n_pressing, 1)
        return np.where(self.touching, share, 0.0)

    def _pierce(self, data: mujoco.MjData, tine: int, R_food: np.ndarray, food_pos: np.ndarray,
                axis_world: np.ndarray, tip_world: np.ndarray, row_world: np.ndarray) -> None:
        if self._n_inserted == 0 and not self.split:
            # The plane a row of tines can wedge open: fixed by the row's direction at entry.
            row_item = R_food.T @ row_world
            if np.hypot(row_item[0], row_item[1]) > 1e-6:
                self._split_force_n = self._item.split_force_n(row_item)
        if self._n_inserted == 0:
            self._weld.engage(data)
            self.slot_m = 0.0
        self.inserted[tine] = True
        self._n_inserted += 1
        # The skin gives way once the tip is through it: the channel starts just behind the tip.
        self.entry_food[tine] = R_food.T @ (tip_world - PUNCTURE_DEPTH_M * axis_world - food_pos)
        self.axis_food[tine] = R_food.T @ axis_world
        self.depth_m[tine] = 0.0
        self._set_collision(tine, enabled=False)

    def _split(self) -> None:
        """Brittle fracture along the tine row: the two halves no longer clamp the tines.

        The item stays one body (MuJoCo bodies cannot be created mid-simulation); what changes
        is what the split does to the hold: the flesh's grip, skin and tear strength drop to the
        residual friction of two loose halves.
        """
        self.split = True
        self._hold_scale = SPLIT_HOLD_FRACTION

    def _release(self, data: mujoco.MjData, tine: int) -> None:
        """The tine has left its channel. Its collision with the item comes back only once the
        tine no longer overlaps the item: re-enabling it inside the flesh would make MuJoCo
        push the item out of a deep penetration."""
        self.inserted[tine] = False
        self._n_inserted -= 1
        self.depth_m[tine] = 0.0
        self.inside_m[tine] = 0.0
        self._ghost[tine] = True
        self._any_ghost = True
        if self._n_inserted == 0:
            self._weld.release(data)

    def _restore_clear_ghosts(self, data: mujoco.MjData, far: bool) -> None:
        """Re-enable collision for released tines that are out of the item (all, when far)."""
        if far:
            clear = np.flatnonzero(self._ghost)
        else:
            R_food = data.xmat[self._food].reshape(3, 3)
            R_fork = data.xmat[self._fork].reshape(3, 3)
            tips = data.xpos[self._fork] + self._tips_fork @ R_fork.T
            w = R_fork[:, 2]
            food_pos = data.xpos[self._food]
            clear = []
            for tine in np.flatnonzero(self._ghost):
                tip = R_food.T @ (tips[tine] - food_pos)
                base = R_food.T @ (tips[tine] - TINE_LENGTH_M * w - food_pos)
                # Overlap along the tine: contacts can take over a shallow one smoothly.
                if self._planes.clip(base, tip)[2] * TINE_LENGTH_M <= GHOST_CLEAR_M:
                    clear.append(tine)
        for tine in clear:
            self._ghost[tine] = False
            self._set_collision(int(tine), enabled=True)
        self._any_ghost = bool(self._ghost.any())

    def _set_collision(self, tine: int, enabled: bool) -> None:
        bit = collision.TINE_BITS[tine]
        aff = self.model.geom_conaffinity
        if enabled:
            aff[self._food_geoms] |= bit & self._base_conaffinity
        else:
            aff[self._food_geoms] &= ~bit
