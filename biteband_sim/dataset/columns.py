"""The table's columns: one row per logged attempt (Parquet schema of ``table/<chunk>.parquet``).

=================  ===================  ======================================================
column             type                 meaning
=================  ===================  ======================================================
row_id             int64                stable id (see ``biteband_sim.dataset.layout``)
food               string               one of ``FOOD_NAMES``
background         string               one of ``BACKGROUNDS``
unit               int64                k, the work unit's index within (food, background)
seed               int64                the world seed (``Simulator(food, seed, ...)``)
action             string               logged strategy name (``VS-0`` ...)
action_id          int64                its id, 0..5
propensity         double               logging probability of the action (1/6)
loss               double               0 success, 1 failure, NaN discarded
outcome            string               success / failure / discarded
reason             string               the primitive's reason (``held``, ``missed``, ...)
discarded          bool                 outcome == discarded
detected           bool                 the detector found the item (perception)
tines_touched      int64                tines that touched the item, 0..4
tines_pierced      int64                tines that pierced it, 0..4
peak_force_n       double               peak tared force magnitude [N]
food_mass_kg       double               the item's mass [kg]
sim_time_s         double               simulated duration of the logged attempt [s]
box_px             list<int64>[4]       detection box in the wrist image [px] (context order)
centre_m           list<double>[3]      perceived item centre, world frame [m]
top_z_m            double               perceived item top height [m]
yaw_rad            double               perceived major-axis yaw [rad]
wall_time_s        double               wall time of the whole unit (all its attempts) [s]
config_hash        string               the manifest's AttemptConfig hash
haptic_<feature>   double               the logged attempt's post hoc haptic features, one
                                        column each, ``primitives.haptics.HAPTIC_FEATURES``
                                        order and units (``haptic_contact_force_n`` [N] ...
                                        ``haptic_carried_force_n`` [N]); NaN in the rows of a
                                        chunk collected before them
full_loss          list<double>[6]      (``--all-actions`` only) loss of every action, NaN
                                        where discarded; ``full_loss[action_id] == loss``
full_outcome       list<string>[6]      (``--all-actions`` only) outcome of every action
full_reason        list<string>[6]      (``--all-actions`` only) reason of every action
=================  ===================  ======================================================

The haptic columns came later: a data set collected before them has none, and it still reads
(``AttemptDataset.has_haptic`` is False; a chunk without them reads as NaN in those columns
when newer chunks have them). Only the logged attempt's features are kept, not the
counterfactual ones of ``--all-actions``.
"""

from __future__ import annotations

from typing import Any

from biteband_sim.dataset.names import N_ACTIONS
from biteband_sim.primitives.haptics import HAPTIC_NAMES

BASE_COLUMNS: tuple[str, ...] = (
    "row_id", "food", "background", "unit", "seed", "action", "action_id", "propensity",
    "loss", "outcome", "reason", "discarded", "detected", "tines_touched", "tines_pierced",
    "peak_force_n", "food_mass_kg", "sim_time_s", "box_px", "centre_m", "top_z_m", "yaw_rad",
    "wall_time_s", "config_hash",
)
HAPTIC_COLUMNS: tuple[str, ...] = tuple(f"haptic_{name}" for name in HAPTIC_NAMES)
FULL_COLUMNS: tuple[str, ...] = ("full_loss", "full_outcome", "full_reason")
# Columns that differ between two runs of the same collection (timings).
NONDETERMINISTIC_COLUMNS: tuple[str, ...] = ("wall_time_s",)


def columns(all_actions: bool, haptic: bool = True) -> tuple[str, ...]:
    """A chunk's column names, in order: base, haptic (``haptic``: a chunk by this code),
    then the ``--all-actions`` ones."""
    return BASE_COLUMNS + (HAPTIC_COLUMNS if haptic else ()) + (FULL_COLUMNS if all_actions else ())


def schema(all_actions: bool, haptic: bool = True) -> Any:
    """The pyarrow schema of a chunk's table (pyarrow imported here, not at module load);
    ``haptic=False``: a chunk of the format before the haptic columns."""
    import pyarrow as pa

    fields = [
        ("row_id", pa.int64()), ("food", pa.string()), ("background", pa.string()),
        ("unit", pa.int64()), ("seed", pa.int64()), ("action", pa.string()),
        ("action_id", pa.int64()), ("propensity", pa.float64()), ("loss", pa.float64()),
        ("outcome", pa.string()), ("reason", pa.string()), ("discarded", pa.bool_()),
        ("detected", pa.bool_()), ("tines_touched", pa.int64()), ("tines_pierced", pa.int64()),
        ("peak_force_n", pa.float64()), ("food_mass_kg", pa.float64()),
        ("sim_time_s", pa.float64()), ("box_px", pa.list_(pa.int64(), 4)),
        ("centre_m", pa.list_(pa.float64(), 3)), ("top_z_m", pa.float64()),
        ("yaw_rad", pa.float64()), ("wall_time_s", pa.float64()), ("config_hash", pa.string()),
    ]
    if haptic:
        fields += [(name, pa.float64()) for name in HAPTIC_COLUMNS]
    if all_actions:
        fields += [("full_loss", pa.list_(pa.float64(), N_ACTIONS)),
                   ("full_outcome", pa.list_(pa.string(), N_ACTIONS)),
                   ("full_reason", pa.list_(pa.string(), N_ACTIONS))]
    assert tuple(name for name, _ in fields) == columns(all_actions, haptic)
    return pa.schema(fields)
