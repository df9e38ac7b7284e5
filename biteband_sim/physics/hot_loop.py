"""The compiled hot loop: one control period of physics with no Python per physics step.

Everything that runs at the physics rate (500 Hz) outside ``mj_step`` is compiled C
(``physics/csrc``, built into ``biteband_sim.physics._hot_loop`` by ``pip install``): the skewer
model's contact scan, puncture, hold yield, release and split (``physics/skewer.py``,
``physics/hold.py`` and their numba kernels are the readable reference), the F/T read
(``scene/ft_sensor.py``) and the force-threshold stop (``control/force_guard.py``). One call,
``HotLoop.advance``, runs a control tick's physics steps; it stands in for the Python loop in
``Simulator._advance_physics`` step for step, in the same order (the skewer model, then
``mj_step``, then the guard), so the two agree on recorded states to rounding
(``tests/physics/test_hot_loop.py``).

Python owns the state: the skewer model's numpy arrays are handed to C by pointer, and its
scalars are copied in before and out after each call, so the reference and the compiled step
can take turns on one simulator. The library is loaded with ``ctypes`` after ``mujoco``, whose
``libmujoco`` it links against; without it (a source checkout never built), ``available()``
is False and the simulator runs the Python reference.
"""

from __future__ import annotations

import ctypes
import importlib.util
import os
from functools import cache
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from biteband_sim.physics import skewer as sk
from biteband_sim.physics.skewer_kernel import ENTRY_SETTLE_M
from biteband_sim.scene.background import LEAF_HEIGHT_M
from biteband_sim.scene.collision import TINE_BITS
from biteband_sim.scene.fork import TINE_LENGTH_M, TINE_THICKNESS_M

if TYPE_CHECKING:
    from biteband_sim.control.force_guard import ForceGuard
    from biteband_sim.scene.ft_sensor import ForceTorqueSensor

# Set to "python" to run the readable reference even where the library is built.
ENV_VAR = "BITEBAND_HOT_LOOP"
_MODULE = "biteband_sim.physics._hot_loop"

_D, _I, _P = ctypes.c_double, ctypes.c_int64, ctypes.c_void_p


def _fields(kind: type, *names: str) -> list[tuple[str, type]]:
    return [(name, kind) for name in names]


class _Constants(ctypes.Structure):
    _fields_ = _fields(_D, "near_distance_m", "puncture_depth_m", "ghost_clear_m",
                       "pierce_lookahead_m", "exit_margin_m", "wedge_tan", "slot_open_m",
                       "slot_grip_fraction", "split_hold_fraction", "bearing_couple_factor",
                       "max_depth_m", "tine_length_m", "tine_thickness_m", "leaf_height_m",
                       "entry_settle_m")


class _Item(ctypes.Structure):
    _fields_ = _fields(_I, "n_parts", "max_faces") + _fields(
        _P, "normals", "offsets", "n_faces", "vertices", "faces", "vert_start", "face_start")


class _Material(ctypes.Structure):
    _fields_ = _fields(_D, "puncture_force_n", "grip_n_per_m", "friction_steel",
                       "skin_tear_force_n", "tear_n_per_m", "cutting_force_n",
                       "fracture_stress_pa")


class _Skewer(ctypes.Structure):
    _fields_ = (
        _fields(_I, "food_body", "fork_body", "tool_site", "eq_id", "food_dof", "ngeom",
                "n_food_geoms")
        + _fields(_P, "food_geoms", "base_conaffinity", "pair_tine", "tine_bits")
        + _fields(_I, "n_soft") + _fields(_P, "soft_geoms", "tips_fork")
        + _fields(_D, "push_gain", "share_depth_m")
        + _fields(_P, "inserted", "touching", "ever_touched", "ghost", "entry_food",
                  "axis_food", "depth_m", "inside_m", "push_n", "tip_in", "status", "hold_out")
        + _fields(_I, "n_inserted", "any_touching", "any_ghost", "any_push", "split",
                  "weld_fresh", "has_split_force", "tear_events")
        + _fields(_D, "slot_m", "hold_scale", "split_force_n"))


class _Sensor(ctypes.Structure):
    _fields_ = (_fields(_I, "force_adr", "torque_adr", "site", "fork_body", "n_act")
                + _fields(_P, "act", "qadr")
                + [("minus_weight", _D * 3), ("bias", _D * 6), ("noise_std", _D * 6),
                   ("noisy", _I), ("noise", _P), ("gain", _D), ("threshold_n", _D),
                   ("filtered", _D * 6), ("has_filtered", _I), ("peak", _D * 6),
                   ("peak_n2", _D), ("tripped", _I)])


_STRUCTS = (_Constants, _Item, _Material, _Skewer, _Sensor)


@cache
def _library() -> ctypes.CDLL | None:
    """The built library, its prototypes set and its struct sizes checked; None if not built."""
    spec = importlib.util.find_spec(_MODULE)
    if spec is None or spec.origin is None:
        return None
    lib = ctypes.CDLL(spec.origin)  # libmujoco is already loaded: `import mujoco` above
    lib.bb_advance.restype = _I
    lib.bb_advance.argtypes = [_P] * 7 + [_I, _I]
    lib.bb_apply.restype = None
    lib.bb_apply.argtypes = [_P] * 6
    lib.bb_read_ft.restype = None
    lib.bb_read_ft.argtypes = [_P] * 3
    lib.bb_struct_sizes.restype = _I
    lib.bb_struct_sizes.argtypes = [_I]
    for which, struct in enumerate(_STRUCTS):
        size = lib.bb_struct_sizes(which)
        if size != ctypes.sizeof(struct):
            raise ImportError(f"{spec.origin}: {struct.__name__[1:]} is {size} bytes in C, "
                              f"{ctypes.sizeof(struct)} in physics/hot_loop.py: rebuild it "
                              "(pip install -e .)")
    return lib


def available() -> bool:
    """Whether the compiled hot loop is built and not switched off (``BITEBAND_HOT_LOOP``)."""
    return os.environ.get(ENV_VAR, "compiled") != "python" and _library() is not None


def _ptr(a: np.ndarray) -> int:
    if not a.flags.c_contiguous:
        raise ValueError("the hot loop needs C-contiguous arrays")
    return a.ctypes.data


def _constants() -> _Constants:
    return _Constants(
        sk.NEAR_DISTANCE_M, sk.PUNCTURE_DEPTH_M, sk.GHOST_CLEAR_M, sk.PIERCE_LOOKAHEAD_M,
        sk.EXIT_MARGIN_M, sk.WEDGE_TAN, sk.SLOT_OPEN_M, sk.SLOT_GRIP_FRACTION,
        sk.SPLIT_HOLD_FRACTION, sk.BEARING_COUPLE_FACTOR, sk.MAX_DEPTH_M, TINE_LENGTH_M,
        TINE_THICKNESS_M, LEAF_HEIGHT_M, ENTRY_SETTLE_M)


def _item_struct(model: sk.SkewerModel, keep: list[np.ndarray]) -> _Item:
    """The item's face planes (the skewer model's padded tables) and its parts' meshes."""
    parts = model._item.parts
    vertices = np.ascontiguousarray(np.vstack([p.vertices_m for p in parts]), dtype=float)
    faces = np.ascontiguousarray(np.vstack([p.faces for p in parts]), dtype=np.int64)
    vert_start = np.cumsum([0] + [len(p.vertices_m) for p in parts]).astype(np.int64)
    face_start = np.cumsum([0] + [len(p.faces) for p in parts]).astype(np.int64)
    arrays = (model._normals, model._offsets, model._n_faces, vertices, faces, vert_start,
              face_start)
    keep.extend(arrays)
    n_parts, max_faces = model._offsets.shape
    return _Item(n_parts, max_faces, *(_ptr(a) for a in arrays))


def _material_struct(model: sk.SkewerModel) -> _Material:
    mat = model.material
    fracture = -1.0 if mat.fracture_stress_pa is None else float(mat.fracture_stress_pa)
    return _Material(mat.puncture_force_n, mat.grip_n_per_m, mat.friction_steel,
                     mat.skin_tear_force_n, mat.tear_n_per_m, mat.cutting_force_n, fracture)


def _skewer_struct(model: sk.SkewerModel, keep: list[np.ndarray]) -> _Skewer:
    """The skewer model's ids and tables, and pointers to its state arrays (not copies)."""
    m = model.model
    ints = [np.ascontiguousarray(a, dtype=np.int64) for a in (
        model._food_geoms, model._base_conaffinity, model._pair_tine_table,
        np.array(TINE_BITS), np.array(model._soft_supports, dtype=np.int64))]
    keep.extend(ints)
    food_geoms, base_aff, pair_tine, bits, soft = ints
    weld = model._weld
    s = _Skewer(food_body=model._food, fork_body=model._fork, tool_site=model._tool_site,
                eq_id=weld.eq_id, food_dof=weld._dof, ngeom=m.ngeom,
                n_food_geoms=len(food_geoms), food_geoms=_ptr(food_geoms),
                base_conaffinity=_ptr(base_aff), pair_tine=_ptr(pair_tine),
                tine_bits=_ptr(bits), n_soft=len(soft), soft_geoms=_ptr(soft),
                tips_fork=_ptr(model._tips_fork), push_gain=model._push_gain,
                share_depth_m=model._share_depth_m)
    for name in ("inserted", "touching", "ever_touched", "entry_food", "axis_food", "depth_m",
                 "inside_m"):
        setattr(s, name, _ptr(getattr(model, name)))
    for name in ("ghost", "push_n", "tip_in", "status", "hold_out"):
        setattr(s, name, _ptr(getattr(model, "_" + name)))
    return s


def _skewer_in(s: _Skewer, model: sk.SkewerModel) -> None:
    """Copy the skewer model's scalars into the struct."""
    s.n_inserted, s.any_touching = model._n_inserted, model._any_touching
    s.any_ghost, s.any_push, s.split = model._any_ghost, model._any_push, model.split
    s.weld_fresh, s.tear_events = model._weld._fresh, model.tear_events
    s.has_split_force = model._split_force_n is not None
    s.split_force_n = model._split_force_n or 0.0
    s.slot_m, s.hold_scale = model.slot_m, model._hold_scale


def _skewer_out(s: _Skewer, model: sk.SkewerModel) -> None:
    """Copy the struct's scalars back into the skewer model."""
    model._n_inserted, model._any_touching = int(s.n_inserted), bool(s.any_touching)
    model._any_ghost, model._any_push, model.split = (
        bool(s.any_ghost), bool(s.any_push), bool(s.split))
    model._weld._fresh, model.tear_events = bool(s.weld_fresh), int(s.tear_events)
    model._split_force_n = float(s.split_force_n) if s.has_split_force else None
    model.slot_m, model._hold_scale = float(s.slot_m), float(s.hold_scale)


class HotLoop:
    """The compiled twin of one simulator's per-step loop (its model, data, skewer model, F/T
    sensor, force guard and arm actuators); rebuild it when any of these is replaced.

    Raises:
        RuntimeError: the library is not built (check ``available()`` first).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, skewer: sk.SkewerModel,
                 ft: ForceTorqueSensor, guard: ForceGuard, act: np.ndarray,
                 qadr: np.ndarray) -> None:
        lib = _library()
        if lib is None:
            raise RuntimeError(f"{_MODULE} is not built: pip install -e . builds it")
        self._lib, self.model, self.data, self.skewer = lib, model, data, skewer
        self._ft, self._guard = ft, guard
        self._keep: list[np.ndarray] = []  # every array a struct points into
        self._constants = _constants()
        self._item = _item_struct(skewer, self._keep)
        self._material = _material_struct(skewer)
        self._skewer = _skewer_struct(skewer, self._keep)
        self._sensor = self._sensor_struct(ft, act, qadr)
        self._args = [ctypes.byref(x) for x in (self._item, self._material, self._constants)]

    def _sensor_struct(self, ft: ForceTorqueSensor, act: np.ndarray, qadr: np.ndarray
                       ) -> _Sensor:
        act64, qadr64 = (np.ascontiguousarray(a, dtype=np.int64) for a in (act, qadr))
        self._keep.extend((act64, qadr64))
        g = _Sensor(force_adr=ft._force_adr, torque_adr=ft._torque_adr, site=ft._site,
                    fork_body=ft._fork_body, n_act=len(act64), act=_ptr(act64),
                    qadr=_ptr(qadr64), noisy=ft._noisy)
        g.minus_weight[:] = ft._minus_weight.tolist()
        g.noise_std[:] = ft._noise.tolist()
        return g

    def apply(self) -> None:
        """One step of the skewer model (``SkewerModel.apply``), compiled."""
        s = self._skewer
        _skewer_in(s, self.skewer)
        self._lib.bb_apply(self.model._address, self.data._address, ctypes.byref(s),
                           *self._args)
        _skewer_out(s, self.skewer)

    def read_ft(self) -> np.ndarray:
        """One tared F/T reading (``ForceTorqueSensor.read``), compiled. (6,)"""
        g, out = self._sensor, np.empty(6)
        g.bias[:] = self._ft._bias.tolist()
        noise = self._ft.standard_normals(1)
        g.noise = 0 if noise is None else _ptr(noise)
        self._lib.bb_read_ft(self.data._address, ctypes.byref(g), _ptr(out))
        return out

    def advance(self, n_steps: int, guard_force_n: float | None) -> tuple[np.ndarray | None,
                                                                          bool]:
        """``Simulator._advance_physics`` after its guard set-up: ``n_steps`` physics steps, the
        skewer model before each, the guard after each when ``guard_force_n`` is set (the
        caller has reset or armed the guard). Returns the guard's peak and trip as it does."""
        s, g, guard = self._skewer, self._sensor, self._guard
        guarded = guard_force_n is not None
        noise = None
        if guarded:
            g.bias[:] = self._ft._bias.tolist()
            noise = self._ft.standard_normals(n_steps)
            g.noise = 0 if noise is None else _ptr(noise)
            _guard_in(g, guard)
        _skewer_in(s, self.skewer)
        tripped = self._lib.bb_advance(self.model._address, self.data._address,
                                       ctypes.byref(s), *self._args, ctypes.byref(g),
                                       n_steps, int(guarded))
        _skewer_out(s, self.skewer)
        if not guarded:
            return None, False
        _guard_out(g, guard)
        return guard.peak, bool(tripped)


def _guard_in(g: _Sensor, guard: ForceGuard) -> None:
    g.gain, g.threshold_n = guard._gain, guard._threshold_n
    g.has_filtered = guard._filtered is not None
    if guard._filtered is not None:
        g.filtered[:] = guard._filtered.tolist()
    g.peak_n2, g.tripped = guard._peak_n2, guard._tripped
    if guard._peak is not None:
        g.peak[:] = guard._peak.tolist()


def _guard_out(g: _Sensor, guard: ForceGuard) -> None:
    guard._filtered = np.array(g.filtered[:]) if g.has_filtered else None
    guard._peak_n2, guard._tripped = float(g.peak_n2), bool(g.tripped)
    guard._peak = np.array(g.peak[:]) if g.peak_n2 >= 0.0 else None
