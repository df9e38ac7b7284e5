"""From food-science test figures to per-tine forces: the one documented scaling rule.

Literature reports firmness as the peak force on a probe of some diameter (Magness-Taylor
penetrometers, texture-analyser cylinder probes), skin strength as the break force of a small
puncture probe, and leaf toughness as punch force per unit perimeter. The skewer model needs
forces on one fork tine: a tip of about 1.5 x 1 mm that tapers from a 2.0 x 1.5 mm shank. Every
food goes through the same functions here, so the foods differ only through their measured
figures. See docs/foods.md for the argument.

Flesh (Bourne's puncture equation, Bourne 1966 J. Food Sci. 31:282): the force on a flat probe
is F = Kc*A + Ks*P (compression of the area A plus shear around the perimeter P). Writing the
firmness pressure sigma = F/A measured on a probe of diameter d, and lambda = Ks/Kc, a probe of
hydraulic diameter d_h = 4A/P needs F = sigma_f * A * (1 + 4*lambda/d_h) with
sigma_f = sigma / (1 + 4*lambda/d). Small tips pay relatively more for the shear around their
edge; lambda = 0.3 mm makes this about 1.8x for the tine tip against an 11 mm Magness-Taylor
probe, which reproduces the apple's 2.2 N at its 77 N Magness-Taylor firmness.

Skins and leaf laminae are membranes: they fail by tearing around the probe edge, so their
break force scales with the tip perimeter, not its area (Aranwela et al. 1999, Onoda et al.
2011, punch tests on leaves; Rolle et al. 2012, grape skin break force on a 2 mm needle probe).

Inside the flesh (cutting, grip, tear) forces follow the flesh firmness pressure with three
dimensionless constants anchored on the apple values of the attempt issue (cutting 0.8 N, grip
45 N/m, tear 300 N/m at 0.81 MPa): the same constants for every food.
"""

from __future__ import annotations

import math

from biteband_sim.errors import ConfigError

# Tine tip and shank as the fork model builds them (biteband_sim.scene.fork: 2.0 x 1.5 mm shank,
# tapering over 5 mm); the tip face the flesh meets is ~1.5 x 1 mm once the taper is 1 mm in.
TIP_WIDTH_M = 0.0015
TIP_THICKNESS_M = 0.0010
TIP_AREA_M2 = TIP_WIDTH_M * TIP_THICKNESS_M
TIP_PERIMETER_M = 2.0 * (TIP_WIDTH_M + TIP_THICKNESS_M)
TIP_HYDRAULIC_DIAMETER_M = 4.0 * TIP_AREA_M2 / TIP_PERIMETER_M
SHANK_WIDTH_M = 0.0020
SHANK_THICKNESS_M = 0.0015
SHANK_PERIMETER_M = 2.0 * (SHANK_WIDTH_M + SHANK_THICKNESS_M)
# Bourne's shear-to-compression ratio Ks/Kc [m]: 0.3 mm (assumed; Bourne reports Ks/Kc of
# the order of 0.1-1 mm for fruit flesh), so that the apple's 2.2 N corresponds to a Magness-
# Taylor firmness of 78.6 N on 11.1 mm, inside the 60-85 N of ripe dessert apples.
BOURNE_SHEAR_RATIO_M = 0.0003
MAGNESS_TAYLOR_11MM_M = 0.0111  # apple/pear plunger diameter (USDA Handbook 66)
MAGNESS_TAYLOR_8MM_M = 0.0079  # 5/16 inch plunger for softer fruit (USDA Handbook 66)

# Anchors (attempt-issue apple: puncture 2.2 N, cutting 0.8 N, grip 45 N/m, tear 300 N/m; its
# flesh firmness pressure follows from 77 N on 11.1 mm). Dimensionless, the same for all foods.
APPLE_MAGNESS_TAYLOR_N = 78.6
_APPLE_FIRMNESS_PA = APPLE_MAGNESS_TAYLOR_N / (math.pi * 0.25 * MAGNESS_TAYLOR_11MM_M**2)
_APPLE_MU_STEEL = 0.25
CUTTING_COEFF = 0.8 / (_APPLE_FIRMNESS_PA * TIP_AREA_M2)  # propagation vs. pressure x tip area
# The grip anchor is the one constant set against the real trials (over all 12 calibrated foods,
# not per food or strategy): the attempt issue's 45 N/m made ripe banana coins, whose grip-to-
# weight ratio is the lowest of all, stay on vertical tines that the real robot lost them from
# in 30 of 30 trials. 0.4 x 45 N/m: the flesh presses on the shank with ~1.3 % of its
# firmness pressure instead of ~3.2 %.
GRIP_CALIBRATION = 0.4
GRIP_COEFF = GRIP_CALIBRATION * 45.0 / (_APPLE_MU_STEEL * _APPLE_FIRMNESS_PA * SHANK_PERIMETER_M)
TEAR_COEFF = 300.0 / (_APPLE_FIRMNESS_PA * SHANK_WIDTH_M)  # bearing stress / firmness


def _edge_factor(diameter_m: float) -> float:
    return 1.0 + 4.0 * BOURNE_SHEAR_RATIO_M / diameter_m


def firmness_pa(force_n: float, probe_diameter_m: float) -> float:
    """Firmness pressure [Pa] of a flat probe reading ``force_n`` at ``probe_diameter_m``."""
    if not (force_n > 0.0 and probe_diameter_m > 0.0):
        raise ConfigError(f"probe force and diameter must be > 0, got {force_n}, {probe_diameter_m}")
    return force_n / (math.pi * 0.25 * probe_diameter_m**2)


def flesh_puncture_n(force_n: float, probe_diameter_m: float) -> float:
    """Force [N] one tine tip needs to break into flesh that reads ``force_n`` on a flat probe of
    ``probe_diameter_m`` (Bourne area + perimeter law)."""
    sigma = firmness_pa(force_n, probe_diameter_m)
    return sigma / _edge_factor(probe_diameter_m) * TIP_AREA_M2 * _edge_factor(TIP_HYDRAULIC_DIAMETER_M)


def membrane_puncture_n(force_n: float, probe_diameter_m: float) -> float:
    """Force [N] one tine tip needs to break a skin/lamina that breaks at ``force_n`` under a
    probe of ``probe_diameter_m`` (perimeter law)."""
    if not (force_n > 0.0 and probe_diameter_m > 0.0):
        raise ConfigError(f"probe force and diameter must be > 0, got {force_n}, {probe_diameter_m}")
    return force_n * TIP_PERIMETER_M / (math.pi * probe_diameter_m)


def cutting_n(flesh_firmness_pa: float) -> float:
    """Axial force [N] to push a tine deeper through flesh once past the surface."""
    return CUTTING_COEFF * flesh_firmness_pa * TIP_AREA_M2


def grip_n_per_m(flesh_firmness_pa: float, friction_steel: float) -> float:
    """Axial holding force [N/m of inserted tine] of flesh closing on the shank: friction x the
    flesh's elastic normal pressure (a fixed fraction of its firmness) x shank perimeter."""
    return friction_steel * GRIP_COEFF * flesh_firmness_pa * SHANK_PERIMETER_M


def tear_n_per_m(flesh_firmness_pa: float) -> float:
    """Lateral force [N/m of inserted tine] at which the flesh fails in bearing against the
    shank's 2 mm face and the channel tears."""
    return TEAR_COEFF * flesh_firmness_pa * SHANK_WIDTH_M


# Contact softness. MuJoCo's solref time constant sets how fast a penetration is pushed out; a
# softer item yields more. The apple (E ~ 4 MPa) keeps the attempt issue's 4 ms, the smallest
# that is safe at the 2 ms step (>= 2 dt); softer items scale as sqrt(E_apple / E) (a contact of
# stiffness ~ E for the same mass), capped at 20 ms.
APPLE_MODULUS_PA = 4.0e6  # apple flesh Young's modulus 3-6 MPa (Mohsenin 1986; Abbott & Lu 1996)
MIN_TIMECONST_S = 0.004
MAX_TIMECONST_S = 0.020


def solref_for(modulus_pa: float) -> tuple[float, float]:
    """(timeconst [s], dampratio) for flesh of Young's modulus ``modulus_pa``."""
    tc = MIN_TIMECONST_S * math.sqrt(APPLE_MODULUS_PA / modulus_pa)
    return (round(min(max(tc, MIN_TIMECONST_S), MAX_TIMECONST_S), 4), 1.0)


def solimp_for(modulus_pa: float) -> tuple[float, float, float, float, float]:
    """MuJoCo impedance: the apple's (0.95, 0.99, 1 mm, 0.5, 2) with the transition width
    growing with softness (a soft item's contact stiffens over a deeper indentation)."""
    width = 0.001 * min(max(math.sqrt(APPLE_MODULUS_PA / modulus_pa), 1.0), 3.0)
    return (0.95, 0.99, round(width, 4), 0.5, 2.0)


# Rolling resistance of a viscoelastic ball (Tabor 1955; Johnson, Contact Mechanics 1985, 9.2):
# lever arm b = (3/16) * alpha * a, with a the Hertz contact radius and alpha the hysteresis loss
# fraction; fruit tissue loses ~30-50 % per load cycle (Mohsenin 1986, ch. 5), alpha = 0.4.
HYSTERESIS_LOSS = 0.4
POISSON_RATIO = 0.45  # turgid plant tissue 0.3-0.5 (Mohsenin 1986)


def rolling_friction_m(mass_kg: float, radius_m: float, modulus_pa: float) -> float:
    """Rolling-resistance lever arm [m] of a ball of ``radius_m`` resting under its weight."""
    e_star = modulus_pa / (1.0 - POISSON_RATIO**2)
    a = (3.0 * mass_kg * 9.81 * radius_m / (4.0 * e_star)) ** (1.0 / 3.0)
    return 3.0 / 16.0 * HYSTERESIS_LOSS * a
