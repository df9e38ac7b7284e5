"""The 18 food types: literature figures, with units and a one-line source each.

Values are typical published ranges for the raw food as served (see docs/foods.md for how they
become per-tine forces). Ripeness 0 is the firm end of each range, 1 the soft end; an item draws
its ripeness uniformly. The six types whose real outcomes are withheld (cauliflower, celery,
cherry_tomato, honeydew, kiwi, strawberry) are set from the same kind of figures and the same
rules as the rest, nothing else. No figure here was chosen from skewering outcomes.
"""

from __future__ import annotations

from biteband_sim.foods import shapes
from biteband_sim.foods.scaling import MAGNESS_TAYLOR_8MM_M, MAGNESS_TAYLOR_11MM_M
from biteband_sim.foods.spec import Figure, FoodSpec, Lamina, Probe

# -- sources (short keys used in the one-line sources below) --------------------------------
MOHSENIN = "Mohsenin, Physical Properties of Plant and Animal Materials, 2nd ed. (1986)"
FAO_DENSITY = "FAO/INFOODS Density Database v2.0 (Charrondiere et al. 2012)"
USDA_HB66 = "USDA Agriculture Handbook 66, commodity firmness notes (Gross et al. 2016)"
ABBOTT = "Abbott, Postharvest Biol. Technol. 15:207 (1999), Magness-Taylor firmness"
BOURNE = "Bourne, Food Texture and Viscosity, 2nd ed. (2002), puncture tests"
ROLLE = "Rolle et al., Am. J. Enol. Vitic. 63:11 (2012), grape skin break force"
ONODA = "Onoda et al., Ecol. Lett. 14:301 (2011), leaf punch/fracture data"
VINCENT = "Vincent, J. Sci. Food Agric. 47:443 (1989), apple flesh fracture"
PROBE_2MM = 0.002  # 2 mm flat needle probe (texture analyser P/2N), used for skins
PROBE_3MM = 0.003
PROBE_5MM = 0.005

# Friction: wet cut produce on smooth steel 0.2-0.3 and on glazed ceramic 0.3-0.45 (juice film
# lubricates); waxy skins and leaves ~0.3-0.4; rough crowns/achenes higher (Mohsenin 1986 ch. 9).
_MU_NOTE = "Mohsenin 1986 ch. 9 (static friction of fruit/vegetables on steel, glass, plywood)"

APPLE = FoodSpec(
    name="apple", cut="cored wedge slice ~6 x 2 x 1.5 cm lying on a cut face",
    shape=shapes.apple_slice, concave=False, rolls=False,
    density=Figure(840.0, "kg/m^3", f"20-25 % intercellular air ({MOHSENIN}; attempt issue)"),
    friction_plate=Figure(0.35, "-", f"wet apple on glazed ceramic 0.3-0.4 ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"wet apple on stainless steel ~0.25 ({_MU_NOTE})"),
    modulus=Figure(4.0e6, "Pa", f"apple flesh E 3-6 MPa ({MOHSENIN})"),
    flesh=Probe(90.0, 68.64, MAGNESS_TAYLOR_11MM_M,
                f"ripe dessert apples 60-90 N on the 11.1 mm Magness-Taylor probe ({ABBOTT})"),
    skin=None, lamina=None,
    fracture_stress=Figure(3.0e5, "Pa", f"apple flesh tensile fracture ~0.3 MPa ({VINCENT})"),
    rgba_firm=(0.97, 0.95, 0.80, 1.0), rgba_soft=(0.93, 0.86, 0.66, 1.0),
    ripeness_means="crisp (0) .. mealy (1) flesh",
)

BANANA = FoodSpec(
    name="banana", cut="round coin 1-1.5 cm thick, peeled",
    shape=shapes.banana_coin, concave=False, rolls=False,
    density=Figure(980.0, "kg/m^3", "pulp just below whole-fruit 1.03 g/cm^3 (Soltani et al. 2011; " + MOHSENIN + ")"),
    friction_plate=Figure(0.30, "-", f"soft sticky-wet pulp on ceramic, estimate ({_MU_NOTE})"),
    friction_steel=Figure(0.18, "-", f"starchy/mucilaginous juice lubricates steel: low end of wet-fruit range ({_MU_NOTE})"),
    modulus=Figure(3.5e5, "Pa", f"ripe banana pulp E 0.2-0.5 MPa ({MOHSENIN})"),
    flesh=Probe(7.0, 3.0, MAGNESS_TAYLOR_8MM_M,
                "eating-ripe (stage 5-7) pulp 3-7 N on 8 mm (Dadzie & Orchard, INIBAP 1997)"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.98, 0.96, 0.82, 1.0), rgba_soft=(0.93, 0.86, 0.62, 1.0),
    ripeness_means="yellow-green tips (0) .. flecked, soft (1)",
)

BELL_PEPPER = FoodSpec(
    name="bell_pepper", cut="strip of fruit wall 5-6 x 1.6-2.2 cm, skin side up",
    shape=shapes.pepper_strip, concave=True, rolls=False,
    density=Figure(960.0, "kg/m^3", f"pepper wall tissue, specific gravity ~0.96 ({FAO_DENSITY})"),
    friction_plate=Figure(0.35, "-", f"cut wall edges on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"crisp, moderately wet tissue on steel ({_MU_NOTE})"),
    modulus=Figure(3.0e6, "Pa", f"crisp pepper wall E 2-5 MPa ({MOHSENIN})"),
    flesh=Probe(45.0, 30.0, MAGNESS_TAYLOR_8MM_M, f"pepper wall 30-45 N on 8 mm, i.e. 0.6-0.9 MPa ({BOURNE})"),
    skin=Probe(5.0, 3.5, PROBE_2MM, f"waxy cuticle + wall break 3.5-5 N on a 2 mm needle ({BOURNE})"),
    lamina=None, fracture_stress=None,
    rgba_firm=(0.85, 0.10, 0.08, 1.0), rgba_soft=(0.78, 0.12, 0.08, 1.0),
    ripeness_means="turgid (0) .. limp (1) wall",
    arches=True,
)

BROCCOLI = FoodSpec(
    name="broccoli", cut="floret: crown 2.6-3.4 cm with a short stalk, lying on its side",
    shape=shapes.broccoli_floret, concave=True, rolls=False,
    density=Figure(650.0, "kg/m^3", f"envelope density of a floret (air between buds; tissue ~1.0) ({FAO_DENSITY})"),
    friction_plate=Figure(0.45, "-", f"bumpy dry crown on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.35, "-", f"dry bud surface on steel ({_MU_NOTE})"),
    modulus=Figure(1.5e6, "Pa", f"floret bulk E ~1-2 MPa ({MOHSENIN})"),
    flesh=Probe(25.0, 15.0, MAGNESS_TAYLOR_8MM_M, f"crown/stalk junction 15-25 N on 8 mm ({BOURNE})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.18, 0.45, 0.15, 1.0), rgba_soft=(0.30, 0.48, 0.18, 1.0),
    ripeness_means="fresh (0) .. wilted (1)",
)

CANTALOUPE = FoodSpec(
    name="cantaloupe", cut="cube 2-2.8 cm, rind removed",
    shape=shapes.melon_cube, concave=False, rolls=False,
    density=Figure(950.0, "kg/m^3", f"ripe muskmelon flesh 0.93-0.97 g/cm^3 ({MOHSENIN})"),
    friction_plate=Figure(0.35, "-", f"juicy cut flesh on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"juicy cut flesh on steel ({_MU_NOTE})"),
    modulus=Figure(6.0e5, "Pa", f"ripe melon flesh E 0.4-1 MPa ({MOHSENIN})"),
    flesh=Probe(15.0, 8.0, MAGNESS_TAYLOR_8MM_M, f"ripe cantaloupe flesh 8-15 N on 8 mm ({USDA_HB66})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.98, 0.65, 0.35, 1.0), rgba_soft=(0.96, 0.58, 0.30, 1.0),
    ripeness_means="firm-ripe (0) .. soft-ripe (1)",
)

CARROT = FoodSpec(
    name="carrot", cut="peeled stick 5.5-6.5 x 1-1.3 x 0.8-1.1 cm",
    shape=shapes.carrot_stick, concave=False, rolls=False,
    density=Figure(1040.0, "kg/m^3", f"raw carrot 1.03-1.05 g/cm^3 (sinks) ({MOHSENIN})"),
    friction_plate=Figure(0.40, "-", f"firm, little free juice, on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"raw carrot on steel ({_MU_NOTE})"),
    modulus=Figure(1.2e7, "Pa", f"raw carrot E 8-20 MPa ({MOHSENIN})"),
    flesh=Probe(35.0, 25.0, PROBE_3MM, f"raw carrot 25-35 N on a 3 mm probe (~3.5-5 MPa) ({BOURNE})"),
    skin=None, lamina=None,
    fracture_stress=Figure(1.0e6, "Pa", f"raw carrot tensile fracture 0.8-1.5 MPa ({MOHSENIN})"),
    rgba_firm=(0.95, 0.45, 0.10, 1.0), rgba_soft=(0.90, 0.45, 0.14, 1.0),
    ripeness_means="crisp (0) .. limp, less turgid (1)",
)

CAULIFLOWER = FoodSpec(
    name="cauliflower", cut="floret: compact curd 2.6-3.4 cm with a short stalk, on its side",
    shape=shapes.cauliflower_floret, concave=True, rolls=False,
    density=Figure(750.0, "kg/m^3", f"curd envelope density (denser than broccoli crown) ({FAO_DENSITY})"),
    friction_plate=Figure(0.45, "-", f"dry granular curd on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.35, "-", f"dry curd on steel ({_MU_NOTE})"),
    modulus=Figure(2.0e6, "Pa", f"curd bulk E ~1.5-3 MPa ({MOHSENIN})"),
    flesh=Probe(30.0, 20.0, MAGNESS_TAYLOR_8MM_M, f"raw curd 20-30 N on 8 mm ({BOURNE})"),
    skin=None, lamina=None,
    fracture_stress=Figure(2.5e5, "Pa", f"crumbly curd, tensile fracture ~0.2-0.3 MPa ({MOHSENIN})"),
    rgba_firm=(0.96, 0.94, 0.86, 1.0), rgba_soft=(0.93, 0.90, 0.78, 1.0),
    ripeness_means="fresh (0) .. stale (1)",
)

CELERY = FoodSpec(
    name="celery", cut="petiole stick 5-6.5 cm, C-shaped section, back up",
    shape=shapes.celery_stick, concave=True, rolls=False,
    density=Figure(950.0, "kg/m^3", f"celery petiole ~0.95 g/cm^3 (floats: aerenchyma) ({FAO_DENSITY})"),
    friction_plate=Figure(0.35, "-", f"wet cut edges on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"wet crisp tissue on steel ({_MU_NOTE})"),
    modulus=Figure(5.0e6, "Pa", f"crisp petiole parenchyma E 3-8 MPa ({MOHSENIN})"),
    flesh=Probe(40.0, 28.0, MAGNESS_TAYLOR_8MM_M, f"petiole parenchyma 28-40 N on 8 mm ({BOURNE})"),
    skin=Probe(4.0, 2.5, PROBE_2MM, f"epidermis + collenchyma strands 2.5-4 N on a 2 mm needle ({BOURNE})"),
    lamina=None,
    fracture_stress=Figure(6.0e5, "Pa", f"crisp petiole snaps across, ~0.5-0.8 MPa ({MOHSENIN})"),
    rgba_firm=(0.62, 0.82, 0.45, 1.0), rgba_soft=(0.68, 0.80, 0.50, 1.0),
    ripeness_means="crisp (0) .. limp (1)",
    arches=True,
)

CHERRY_TOMATO = FoodSpec(
    name="cherry_tomato", cut="whole cherry tomato 2.2-3 cm",
    shape=shapes.cherry_tomato, concave=False, rolls=True,
    density=Figure(990.0, "kg/m^3", f"tomato fruit 0.95-1.01 g/cm^3 ({MOHSENIN})"),
    friction_plate=Figure(0.30, "-", f"smooth waxy skin on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"waxy skin on steel ({_MU_NOTE})"),
    modulus=Figure(8.0e5, "Pa", f"whole-fruit effective E 0.5-1.5 MPa ({MOHSENIN})"),
    flesh=Probe(10.0, 6.0, MAGNESS_TAYLOR_8MM_M, f"pericarp 6-10 N on 8 mm ({USDA_HB66})"),
    skin=Probe(5.0, 3.0, PROBE_2MM, f"cherry tomato skin break 3-5 N on a 2 mm needle ({BOURNE})"),
    lamina=None, fracture_stress=None,
    rgba_firm=(0.86, 0.16, 0.10, 1.0), rgba_soft=(0.80, 0.10, 0.08, 1.0),
    ripeness_means="firm red (0) .. soft red (1)",
)

GRAPE = FoodSpec(
    name="grape", cut="whole green seedless grape 1.6-2 cm",
    shape=shapes.grape, concave=False, rolls=True,
    density=Figure(1090.0, "kg/m^3", f"table grape berries 1.07-1.10 g/cm^3 (sugar; sink) ({MOHSENIN})"),
    friction_plate=Figure(0.30, "-", f"waxy bloom on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"waxy skin on steel ({_MU_NOTE})"),
    modulus=Figure(5.0e5, "Pa", f"whole-berry effective E 0.3-0.8 MPa ({ROLLE})"),
    flesh=Probe(2.0, 1.0, MAGNESS_TAYLOR_8MM_M, f"soft pulp, 1-2 N on 8 mm ({ROLLE})"),
    skin=Probe(0.9, 0.55, PROBE_2MM, f"table grape skin break 0.55-0.9 N on a 2 mm needle ({ROLLE})"),
    lamina=None, fracture_stress=None,
    rgba_firm=(0.62, 0.78, 0.35, 1.0), rgba_soft=(0.70, 0.78, 0.38, 1.0),
    ripeness_means="crunchy (0) .. soft (1) berry",
)

RED_GRAPE = FoodSpec(
    name="red_grape", cut="whole red seedless grape 1.7-2.1 cm",
    shape=shapes.red_grape, concave=False, rolls=True,
    density=Figure(1090.0, "kg/m^3", f"table grape berries 1.07-1.10 g/cm^3 ({MOHSENIN})"),
    friction_plate=Figure(0.30, "-", f"waxy bloom on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"waxy skin on steel ({_MU_NOTE})"),
    modulus=Figure(5.5e5, "Pa", f"whole-berry effective E 0.3-0.8 MPa ({ROLLE})"),
    flesh=Probe(2.5, 1.2, MAGNESS_TAYLOR_8MM_M, f"firm-fleshed red table grapes 1.2-2.5 N on 8 mm ({ROLLE})"),
    skin=Probe(1.0, 0.6, PROBE_2MM, f"red table grape skin break 0.6-1.0 N on a 2 mm needle ({ROLLE})"),
    lamina=None, fracture_stress=None,
    rgba_firm=(0.55, 0.12, 0.22, 1.0), rgba_soft=(0.42, 0.08, 0.20, 1.0),
    ripeness_means="crunchy (0) .. soft (1) berry",
)

HONEYDEW = FoodSpec(
    name="honeydew", cut="cube 2-2.8 cm, rind removed",
    shape=shapes.melon_cube, concave=False, rolls=False,
    density=Figure(960.0, "kg/m^3", f"honeydew flesh 0.94-0.98 g/cm^3 ({MOHSENIN})"),
    friction_plate=Figure(0.35, "-", f"juicy cut flesh on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.25, "-", f"juicy cut flesh on steel ({_MU_NOTE})"),
    modulus=Figure(9.0e5, "Pa", f"honeydew flesh E 0.6-1.2 MPa, firmer than cantaloupe ({MOHSENIN})"),
    flesh=Probe(25.0, 12.0, MAGNESS_TAYLOR_8MM_M, f"ripe honeydew flesh 12-25 N on 8 mm ({USDA_HB66})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.80, 0.92, 0.62, 1.0), rgba_soft=(0.84, 0.92, 0.66, 1.0),
    ripeness_means="firm-ripe (0) .. soft-ripe (1)",
)

KALE = FoodSpec(
    name="kale", cut="torn curly-kale piece ~3.5 x 3 cm, rib removed",
    shape=shapes.kale_leaf, concave=True, rolls=False, density=None,
    friction_plate=Figure(0.35, "-", f"waxy cuticle on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"waxy cuticle on steel ({_MU_NOTE})"),
    modulus=Figure(2.0e6, "Pa", f"contact stiffness of a curled leaf, order of 1-3 MPa ({ONODA})"),
    flesh=None, skin=None,
    lamina=Lamina(500.0, 350.0, 0.0006, 0.50, 0.0020,
                  f"tough brassica lamina: punch 0.35-0.5 N/mm, 0.6 mm, ~500 g/m^2 fresh ({ONODA})"),
    fracture_stress=None,
    rgba_firm=(0.14, 0.36, 0.20, 1.0), rgba_soft=(0.22, 0.40, 0.22, 1.0),
    ripeness_means="crisp (0) .. wilted (1)",
)

KIWI = FoodSpec(
    name="kiwi", cut="peeled half-round 1-1.4 cm thick, lying on a cut face",
    shape=shapes.kiwi_chunk, concave=False, rolls=False,
    density=Figure(1050.0, "kg/m^3", f"kiwifruit 1.04-1.06 g/cm^3 (sinks) ({MOHSENIN})"),
    friction_plate=Figure(0.35, "-", f"juicy cut flesh on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.22, "-", f"juicy, mucilaginous flesh on steel ({_MU_NOTE})"),
    modulus=Figure(5.0e5, "Pa", f"ripe kiwifruit outer pericarp E 0.3-0.8 MPa ({MOHSENIN})"),
    flesh=Probe(10.0, 5.0, MAGNESS_TAYLOR_8MM_M, f"ready-to-eat kiwifruit 5-10 N on 7.9 mm ({USDA_HB66})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.55, 0.70, 0.20, 1.0), rgba_soft=(0.50, 0.66, 0.18, 1.0),
    ripeness_means="firm-ripe (0) .. soft-ripe (1)",
)

LETTUCE = FoodSpec(
    name="lettuce", cut="torn romaine piece ~3.5 x 3 cm, a stretch of vein along it",
    shape=shapes.lettuce_leaf, concave=True, rolls=False, density=None,
    friction_plate=Figure(0.45, "-", f"wet, conforming leaf on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"wet leaf on steel ({_MU_NOTE})"),
    modulus=Figure(1.0e6, "Pa", f"contact stiffness of a soft leaf, order of 1 MPa ({ONODA})"),
    flesh=None, skin=None,
    lamina=Lamina(200.0, 120.0, 0.0004, 0.30, 0.0015,
                  f"soft lettuce lamina: punch 0.12-0.2 N/mm, 0.4 mm, ~300 g/m^2 fresh ({ONODA})"),
    fracture_stress=None,
    rgba_firm=(0.55, 0.80, 0.35, 1.0), rgba_soft=(0.62, 0.80, 0.40, 1.0),
    ripeness_means="crisp (0) .. wilted (1)",
)

PINEAPPLE = FoodSpec(
    name="pineapple", cut="chunk from a ring, ~2.7 x 2 x 1.6 cm",
    shape=shapes.pineapple_chunk, concave=False, rolls=False,
    density=Figure(990.0, "kg/m^3", f"pineapple flesh 0.97-1.01 g/cm^3 ({FAO_DENSITY})"),
    friction_plate=Figure(0.40, "-", f"fibrous, juicy flesh on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"fibrous flesh on steel ({_MU_NOTE})"),
    modulus=Figure(2.0e6, "Pa", f"fibrous pineapple flesh E 1-3 MPa ({MOHSENIN})"),
    flesh=Probe(30.0, 18.0, MAGNESS_TAYLOR_8MM_M, f"ripe pineapple flesh 18-30 N on 8 mm ({USDA_HB66})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.98, 0.88, 0.35, 1.0), rgba_soft=(0.97, 0.82, 0.30, 1.0),
    ripeness_means="firm (0) .. soft, translucent (1)",
)

SPINACH = FoodSpec(
    name="spinach", cut="whole baby-spinach leaf ~3.3 x 2.5 cm",
    shape=shapes.spinach_leaf, concave=True, rolls=False, density=None,
    friction_plate=Figure(0.45, "-", f"wet, conforming leaf on ceramic ({_MU_NOTE})"),
    friction_steel=Figure(0.30, "-", f"wet leaf on steel ({_MU_NOTE})"),
    modulus=Figure(1.0e6, "Pa", f"contact stiffness of a soft leaf, order of 1 MPa ({ONODA})"),
    flesh=None, skin=None,
    lamina=Lamina(250.0, 150.0, 0.00045, 0.35, 0.0012,
                  f"spinach lamina: punch 0.15-0.25 N/mm, 0.45 mm, ~350 g/m^2 fresh ({ONODA})"),
    fracture_stress=None,
    rgba_firm=(0.12, 0.38, 0.12, 1.0), rgba_soft=(0.18, 0.40, 0.15, 1.0),
    ripeness_means="crisp (0) .. wilted (1)",
)

STRAWBERRY = FoodSpec(
    name="strawberry", cut="half berry cut lengthwise, lying on the cut face",
    shape=shapes.strawberry_half, concave=False, rolls=False,
    density=Figure(930.0, "kg/m^3", f"strawberries 0.90-0.95 g/cm^3 (float: air in the receptacle) ({MOHSENIN})"),
    friction_plate=Figure(0.40, "-", f"achenes roughen the skin side; juicy cut face ({_MU_NOTE})"),
    friction_steel=Figure(0.28, "-", f"juicy flesh on steel ({_MU_NOTE})"),
    modulus=Figure(3.0e5, "Pa", f"ripe strawberry E 0.2-0.5 MPa ({MOHSENIN})"),
    flesh=Probe(5.0, 2.5, PROBE_5MM, f"ripe strawberries 2.5-5 N on a 5 mm probe ({USDA_HB66})"),
    skin=None, lamina=None, fracture_stress=None,
    rgba_firm=(0.90, 0.15, 0.18, 1.0), rgba_soft=(0.78, 0.08, 0.14, 1.0),
    ripeness_means="firm-ripe (0) .. soft-ripe (1)",
)

SPECS: tuple[FoodSpec, ...] = (
    APPLE, BANANA, BELL_PEPPER, BROCCOLI, CANTALOUPE, CARROT, CAULIFLOWER, CELERY, CHERRY_TOMATO,
    GRAPE, HONEYDEW, KALE, KIWI, LETTUCE, PINEAPPLE, RED_GRAPE, SPINACH, STRAWBERRY,
)
