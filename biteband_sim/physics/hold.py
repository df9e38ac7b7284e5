"""How the flesh holds inserted tines: a weld between fork and item that yields at its caps.

While at least one tine is inside the item, a weld equality constraint ties the item to the
fork. MuJoCo solves it implicitly, together with the contacts, so the hold needs no explicit
spring whose stiffness the item's small mass would bound, and its force reaches the F/T sensor
like any other force on the fork. After every step the weld's wrench on the item is read back
from the constraint forces, in the fork frame, for the skewer model to compare with what the
flesh can carry (``physics/hold_kernel.py``): past a cap, the weld's rest pose moves
(``give_way``) or turns (``turn_to``) toward the item's actual pose by the share of its elastic
offset that the excess carries, so the load falls back to the cap: the tines slide along their
axis, tear sideways through the flesh, or turn in it (a rigid-plastic joint).
"""

from __future__ import annotations

import mujoco
import numpy as np

# Softness of the weld, as MuJoCo's direct (negative) solref: stiffness 2500 s^-2, that of its
# default 20 ms time constant, and a light damping of 10 s^-1 instead of the ~100 s^-1 of a
# critically damped 20 ms constraint, so that an item sliding off the tines is not held back
# by viscous drag (it slides at a few cm/s). The rest pose follows the item only after each
# step, so while the tines slide at 3 cm/s the load overshoots its cap by the weld's stiffness
# times one step's travel (~0.06 mm): a fraction of a newton here, where a 4 ms weld gave 10 N
# for a 1 N cap. An item hanging from the tines sits within a fraction of a millimetre of its
# rest pose.
WELD_SOLREF = (-2500.0, -10.0)
WELD_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
# MuJoCo scales a constraint's force by the mass it moves, so a weld of the same solref is
# softer in newtons per millimetre for a lighter item: under 0.1 N a 0.3 g leaf gives twice as
# far as a 1 g item (1.3 against 0.7 mm, tests/physics/test_hold.py). In a traced lettuce VS-0
# attempt the fork pressed the pierced leaf against the plate through the weld and then rose:
# the weld's play let the four tines slide out of the 3 mm vein before the leaf moved (play of
# the numerical hold, not of the flesh). Below this mass the weld is stiffened to this mass's
# newtons per millimetre, with the same damping ratio.
WELD_MIN_MASS_KG = 0.001


def weld_solref(mass_kg: float) -> tuple[float, float]:
    """The weld's direct solref (stiffness, damping) for an item of ``mass_kg``."""
    stiffen = max(1.0, WELD_MIN_MASS_KG / mass_kg)
    return (WELD_SOLREF[0] * stiffen, WELD_SOLREF[1] * float(np.sqrt(stiffen)))


SKEWER_WELD = "skewer_weld"  # the equality constraint: the flesh holding the tines


def add_skewer_weld(spec: mujoco.MjSpec, fork_body: str, food_body: str, mass_kg: float) -> None:
    """Add the fork-item weld to a scene's spec before it is compiled: inactive until a tine
    pierces (``WeldHold.engage``), softened for an item of ``mass_kg`` (``weld_solref``)."""
    spec.add_equality(name=SKEWER_WELD, type=mujoco.mjtEq.mjEQ_WELD,
                      objtype=mujoco.mjtObj.mjOBJ_BODY, name1=fork_body, name2=food_body,
                      active=False, solref=list(weld_solref(mass_kg)), solimp=list(WELD_SOLIMP))


_EQUALITY = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)


class WeldHold:
    """The fork-item weld of one scene: engage, read its wrench, yield at the caps, release."""

    def __init__(self, model: mujoco.MjModel, eq_id: int, fork_body: int, food_body: int,
                 food_dof: int) -> None:
        self.model = model
        self.eq_id = eq_id
        self._fork = fork_body
        self._food = food_body
        self._dof = food_dof
        self._res = np.zeros(model.nv)
        self._q = np.zeros(4)
        self._q2 = np.zeros(4)
        self._v = np.zeros(3)
        self._fresh = False

    def is_engaged(self, data: mujoco.MjData) -> bool:
        return bool(data.eq_active[self.eq_id])

    def engage(self, data: mujoco.MjData) -> None:
        """Weld the item to the fork where it is now (zero offset)."""
        pos, quat = self._relative_pose(data)
        eq = self.model.eq_data[self.eq_id]
        eq[0:3] = 0.0  # anchor: the item's body origin
        eq[3:6] = pos
        eq[6:10] = quat
        eq[10] = 1.0  # torque scale
        data.eq_active[self.eq_id] = 1
        self._fresh = True  # the constraint forces of the last step are not the weld's yet

    def release(self, data: mujoco.MjData) -> None:
        data.eq_active[self.eq_id] = 0

    def wrench_on_item(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(force, torque) the weld applied to the item in the last step, fork frame (zero right
        after engaging: the last step's constraint forces were not the weld's)."""
        if self._fresh:
            self._fresh = False
            return np.zeros(3), np.zeros(3)
        n = data.nefc
        vec = np.zeros(n)
        if data.ne == 6 and n >= 6 and data.efc_id[0] == self.eq_id and \
                data.efc_type[0] == _EQUALITY:
            vec[:6] = data.efc_force[:6]  # equality rows come first: the weld is the only one
        else:
            mask = (data.efc_type[:n] == _EQUALITY) & \
                (data.efc_id[:n] == self.eq_id)
            if not mask.any():
                return np.zeros(3), np.zeros(3)
            vec[mask] = data.efc_force[:n][mask]
        mujoco.mj_mulJacTVec(self.model, data, self._res, vec)
        R_fork = data.xmat[self._fork].reshape(3, 3)
        R_food = data.xmat[self._food].reshape(3, 3)
        force_world = self._res[self._dof:self._dof + 3]
        torque_world = R_food @ self._res[self._dof + 3:self._dof + 6]  # free joint: local
        return R_fork.T @ force_world, R_fork.T @ torque_world

    def give_way(self, data: mujoco.MjData, keep: np.ndarray) -> np.ndarray:
        """Move the weld's rest position toward the item's actual position, keeping the share
        ``keep`` (per fork axis) of the elastic offset: the flesh gives way (tines slide, tear).
        Returns the rest position's move in the fork frame [m]."""
        eq = self.model.eq_data[self.eq_id]
        pos, _ = self._relative_pose(data)
        move = (pos - eq[3:6]) * (1.0 - keep)
        eq[3:6] += move
        return move

    def turn_to(self, data: mujoco.MjData, torque: np.ndarray,
                caps_n_m: tuple[float, float, float]) -> bool:
        """Turn the weld's rest pose toward the item's pose about each fork axis whose torque
        exceeds its cap (the tines turn in the flesh); True if it turned."""
        tx, ty, tz = torque.tolist()
        cx, cy, cz = caps_n_m
        if abs(tx) <= cx and abs(ty) <= cy and abs(tz) <= cz:  # the common case, in scalars
            return False
        over = np.abs(torque) > np.asarray(caps_n_m)
        if not over.any():
            return False
        eq = self.model.eq_data[self.eq_id]
        _, quat = self._relative_pose(data)
        # Rotation offset in the fork frame: actual = exp(phi) * rest.
        mujoco.mju_negQuat(self._q, eq[6:10])
        mujoco.mju_mulQuat(self._q2, quat, self._q)
        mujoco.mju_quat2Vel(self._v, self._q2, 1.0)
        keep = np.where(over, np.asarray(caps_n_m) / np.maximum(np.abs(torque), 1e-12), 1.0)
        step = self._v * (1.0 - keep)  # the part of the offset the flesh gives way to
        angle = float(np.linalg.norm(step))
        if angle > 0.0:
            mujoco.mju_axisAngle2Quat(self._q, step / angle, angle)
            mujoco.mju_mulQuat(self._q2, self._q, eq[6:10].copy())
            mujoco.mju_normalize4(self._q2)
            eq[6:10] = self._q2
        return True

    def _relative_pose(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """The item's pose in the fork frame: (position [m], wxyz quaternion)."""
        R_fork = data.xmat[self._fork].reshape(3, 3)
        pos = R_fork.T @ (data.xpos[self._food] - data.xpos[self._fork])
        mujoco.mju_negQuat(self._q, data.xquat[self._fork])
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, self._q, data.xquat[self._food])
        return pos, quat


__all__ = ["SKEWER_WELD", "WELD_MIN_MASS_KG", "WELD_SOLIMP", "WELD_SOLREF", "WeldHold",
           "add_skewer_weld", "weld_solref"]
