/* The exported entry points: one control period of physics with the skewer model acting before
 * each step and, in the pushing phases, the force guard watching the F/T sensor after each (a
 * port of runner/simulator.py's Simulator._advance_physics). */
#include "hot_loop.h"

int64_t bb_advance(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                   const bb_material* mat, const bb_constants* c, bb_sensor* g,
                   int64_t n_steps, int64_t guarded) {
  if (!guarded && bb_skewer_is_idle(d, s, c)) {
    bb_skewer_apply(m, d, s, item, mat, c);  /* clears what the last active step left */
    for (int64_t i = 0; i < n_steps; i++) mj_step(m, d);
    return 0;
  }
  for (int64_t i = 0; i < n_steps; i++) {
    bb_skewer_apply(m, d, s, item, mat, c);
    mj_step(m, d);
    if (!guarded) continue;
    double wrench[6];
    bb_ft_read(d, g, i, wrench);
    if (bb_guard_update(g, wrench)) {
      for (int64_t j = 0; j < g->n_act; j++) d->ctrl[g->act[j]] = d->qpos[g->qadr[j]];
    }
  }
  return guarded ? g->tripped : 0;
}

void bb_apply(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
              const bb_material* mat, const bb_constants* c) {
  bb_skewer_apply(m, d, s, item, mat, c);
}

/* One tared F/T reading (the sensor's first noise draw, if noisy). */
void bb_read_ft(const mjData* d, const bb_sensor* g, double out[6]) { bb_ft_read(d, g, 0, out); }

/* sizeof of the structs, for the ctypes mirror's check: 0 constants, 1 item, 2 material,
 * 3 skewer, 4 sensor. */
int64_t bb_struct_sizes(int64_t which) {
  switch (which) {
    case 0: return (int64_t)sizeof(bb_constants);
    case 1: return (int64_t)sizeof(bb_item);
    case 2: return (int64_t)sizeof(bb_material);
    case 3: return (int64_t)sizeof(bb_skewer);
    case 4: return (int64_t)sizeof(bb_sensor);
    default: return -1;
  }
}
