"""The 6-axis force/torque sensor between wrist and fork: reading, noise, taring.

MuJoCo's ``force``/``torque`` sensors at the ``ft`` site report what the fork (the child body)
transmits to the sensor's mounting half, in the site frame: at rest that is the fork's own
weight. A tared reading removes a bias captured at rest *and* the weight of the fork for its
current orientation, so a tilted fork reads zero when it touches nothing. The tared force is
the force the surroundings (food, plate) exert on the fork, in the fork frame; positive z
pushes the fork along its tines, i.e. a tine tip pressed onto food reads negative z.
"""

from __future__ import annotations

import mujoco
import numpy as np

from biteband_sim.errors import ConfigError

GRAVITY_M_S2 = 9.81
# ATI Nano25 (SI-125-3 calibration) resolution: 1/24 N force, 1/1320 N m torque; we use these
# as the default noise standard deviations.
NANO25_FORCE_NOISE_N = 1.0 / 24.0
NANO25_TORQUE_NOISE_NM = 1.0 / 1320.0


class ForceTorqueSensor:
    """Reads the fork's F/T sensor with optional Gaussian noise from a seeded generator."""

    def __init__(self, model: mujoco.MjModel, force_sensor: str, torque_sensor: str,
                 site: str, fork_body: str, rng: np.random.Generator,
                 force_noise_n: float = NANO25_FORCE_NOISE_N,
                 torque_noise_nm: float = NANO25_TORQUE_NOISE_NM) -> None:
        if force_noise_n < 0 or torque_noise_nm < 0:
            raise ConfigError("F/T noise standard deviations must be >= 0")
        self._force_adr = int(model.sensor_adr[model.sensor(force_sensor).id])
        self._torque_adr = int(model.sensor_adr[model.sensor(torque_sensor).id])
        self._site = model.site(site).id
        self._fork_body = model.body(fork_body).id
        self._subtree_mass = float(model.body_subtreemass[self._fork_body])
        self._rng = rng
        self._noise = np.array([force_noise_n] * 3 + [torque_noise_nm] * 3)
        self._noisy = bool(self._noise.any())
        self._bias = np.zeros(6)
        self._gravity = np.array(model.opt.gravity, dtype=float)
        self._minus_weight = -self._subtree_mass * self._gravity  # world frame [N]
        self._minus_weight_list = self._minus_weight.tolist()

    def raw(self, data: mujoco.MjData) -> np.ndarray:
        """Untared reading [Fx, Fy, Fz, Tx, Ty, Tz] in the site frame, with noise. (6,)"""
        out = np.empty(6)
        out[:3] = data.sensordata[self._force_adr:self._force_adr + 3]
        out[3:] = data.sensordata[self._torque_adr:self._torque_adr + 3]
        if self._noisy:
            # The same draws as ``normal(0, sigma)`` (loc + sigma * z), at a tenth of the cost.
            out += self._rng.standard_normal(6) * self._noise
        return out

    def standard_normals(self, n_reads: int) -> np.ndarray | None:
        """The noise draws the next ``n_reads`` reads would take, (n_reads, 6) standard
        normals in draw order (for the compiled hot loop, ``physics/hot_loop.py``); None when
        the sensor is noiseless (it draws nothing)."""
        return self._rng.standard_normal((n_reads, 6)) if self._noisy else None

    def own_weight(self, data: mujoco.MjData) -> np.ndarray:
        """What the fork's own weight makes the sensor read at the current orientation. (6,)"""
        R = data.site_xmat[self._site].reshape(3, 3)
        lx, ly, lz = (data.subtree_com[self._fork_body] - data.site_xpos[self._site]).tolist()
        # The sensor reports the child's load on the parent: the weight itself, as seen by the
        # site (sign verified against MuJoCo in tests/scene/test_ft_sensor.py). The torque is
        # lever x (-weight), written out: np.cross costs ~10 us on single vectors.
        wx, wy, wz = self._minus_weight_list
        out = np.empty(6)
        out[:3] = self._minus_weight @ R
        out[3:] = np.array((ly * wz - lz * wy, lz * wx - lx * wz, lx * wy - ly * wx)) @ R
        return out

    def tare(self, data: mujoco.MjData, samples: int = 1) -> None:
        """Capture the bias so that the current (contact-free, still) state reads zero."""
        readings = [self.raw(data) - self.own_weight(data) for _ in range(max(1, samples))]
        self._bias = np.mean(readings, axis=0)

    def read(self, data: mujoco.MjData) -> np.ndarray:
        """Tared reading: external (non-gravity) wrench on the fork in the fork frame. (6,)"""
        out = self.raw(data)
        out -= self.own_weight(data)
        out -= self._bias
        return out
