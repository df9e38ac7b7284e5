/* The skewer model per physics step: a port of physics/skewer.py's SkewerModel.apply and of
 * physics/skewer_kernel.py's channel_geometry. Frames: the channels live in the item frame;
 * kinematics come in world. */
#include <math.h>
#include <string.h>

#include "hot_loop.h"

#define R(x, b, a, k) ((x)[9 * (b) + 3 * (a) + (k)])
#define KEEP 0
#define RELEASED 1
#define TORQUE_CAPS 3
#define KEEP_ACROSS 6
#define KEEP_ALONG 7
#define TEARS 8

/* Rt @ (p - o) for a body's rotation R (row-major 3x3): a world point in that body's frame. */
static void to_body(const double* Rm, const double p[3], const double o[3], double out[3]) {
  const double dp[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
  for (int a = 0; a < 3; a++) out[a] = Rm[a] * dp[0] + Rm[3 + a] * dp[1] + Rm[6 + a] * dp[2];
}

static void rotate_t(const double* Rm, const double v[3], double out[3]) {
  for (int a = 0; a < 3; a++) out[a] = Rm[a] * v[0] + Rm[3 + a] * v[1] + Rm[6 + a] * v[2];
}

/* The tine tips in world: fork_pos + tips_fork @ R_fork^T. */
static void tips_world(const mjData* d, const bb_skewer* s, double tips[BB_N_TINES][3]) {
  const double* Rf = d->xmat + 9 * s->fork_body;
  const double* fp = d->xpos + 3 * s->fork_body;
  for (int t = 0; t < BB_N_TINES; t++) {
    const double* p = s->tips_fork + 3 * t;
    for (int a = 0; a < 3; a++)
      tips[t][a] = fp[a] + (p[0] * Rf[3 * a] + p[1] * Rf[3 * a + 1] + p[2] * Rf[3 * a + 2]);
  }
}

int bb_skewer_is_idle(const mjData* d, const bb_skewer* s, const bb_constants* c) {
  if (s->n_inserted) return 0;
  const double* tool = d->site_xpos + 3 * s->tool_site;
  const double* food = d->xpos + 3 * s->food_body;
  const double dx = tool[0] - food[0], dy = tool[1] - food[1], dz = tool[2] - food[2];
  return dx * dx + dy * dy + dz * dz > c->near_distance_m * c->near_distance_m;
}

static void set_collision(mjModel* m, const bb_skewer* s, int tine, int enabled) {
  const int64_t bit = s->tine_bits[tine];
  for (int64_t i = 0; i < s->n_food_geoms; i++) {
    int* aff = m->geom_conaffinity + s->food_geoms[i];
    if (enabled) *aff |= (int)(bit & s->base_conaffinity[i]);
    else *aff &= (int)~bit;
  }
}

static void restore_clear_ghosts(mjModel* m, const mjData* d, bb_skewer* s, const bb_item* item,
                                 const bb_constants* c, int far) {
  int clear[BB_N_TINES] = {0};
  if (far) {
    for (int t = 0; t < BB_N_TINES; t++) clear[t] = s->ghost[t];
  } else {
    double tips[BB_N_TINES][3];
    tips_world(d, s, tips);
    const double* Rf = d->xmat + 9 * s->fork_body;
    const double* Ri = d->xmat + 9 * s->food_body;
    const double* ip = d->xpos + 3 * s->food_body;
    const double w[3] = {Rf[2], Rf[5], Rf[8]};
    for (int t = 0; t < BB_N_TINES; t++) {
      if (!s->ghost[t]) continue;
      double tip[3], base[3], base_w[3], first, last, frac;
      to_body(Ri, tips[t], ip, tip);
      for (int a = 0; a < 3; a++) base_w[a] = tips[t][a] - c->tine_length_m * w[a];
      to_body(Ri, base_w, ip, base);
      bb_clip(item, base, tip, &first, &last, &frac);
      clear[t] = frac * c->tine_length_m <= c->ghost_clear_m;
    }
  }
  s->any_ghost = 0;
  for (int t = 0; t < BB_N_TINES; t++) {
    if (clear[t]) {
      s->ghost[t] = 0;
      set_collision(m, s, t, 1);
    }
    s->any_ghost |= s->ghost[t];
  }
}

/* The touching tines' total push shared among every tine pressing the flesh. */
static double shared_push(const mjData* d, const bb_skewer* s, const bb_item* item,
                          const double axial[BB_N_TINES]) {
  double total = 0.0;
  int n_pressing = 0, any_candidate = 0;
  for (int t = 0; t < BB_N_TINES; t++) {
    if (s->touching[t]) {
      total += fabs(axial[t]);
      n_pressing++;
    } else if (!s->inserted[t]) {
      any_candidate = 1;
    }
  }
  if (any_candidate) {
    const double* Rf = d->xmat + 9 * s->fork_body;
    const double* Ri = d->xmat + 9 * s->food_body;
    const double* ip = d->xpos + 3 * s->food_body;
    const double axis[3] = {Rf[2], Rf[5], Rf[8]};
    double w_item[3], tips[BB_N_TINES][3];
    rotate_t(Ri, axis, w_item);
    tips_world(d, s, tips);
    for (int t = 0; t < BB_N_TINES; t++) {
      if (s->touching[t] || s->inserted[t]) continue;
      double tip[3], end[3], first, last, frac;
      to_body(Ri, tips[t], ip, tip);
      for (int a = 0; a < 3; a++) end[a] = tip[a] + s->share_depth_m * w_item[a];
      bb_clip(item, tip, end, &first, &last, &frac);
      if (frac > 0.0) n_pressing++;
    }
  }
  return total / (double)(n_pressing > 1 ? n_pressing : 1);
}

/* A sheet pressed onto a support that gives: the path ahead crosses it and ends in a leaf. */
static int over_soft_support(const mjModel* m, const mjData* d, const bb_skewer* s,
                             const bb_item* item, const bb_constants* c, const double tip[3],
                             const double ahead[3], const double ahead_world[3]) {
  double first, last, frac;
  bb_clip(item, tip, ahead, &first, &last, &frac);
  if (frac <= 0.0) return 0;
  for (int64_t i = 0; i < s->n_soft; i++) {
    const int64_t g = s->soft_geoms[i];
    const double a = m->geom_size[3 * g], b = m->geom_size[3 * g + 1],
                 cz = m->geom_size[3 * g + 2];
    double p[3];
    to_body(d->geom_xmat + 9 * g, ahead_world, d->geom_xpos + 3 * g, p);
    if (p[2] > cz - c->leaf_height_m &&
        (p[0] / a) * (p[0] / a) + (p[1] / b) * (p[1] / b) + (p[2] / cz) * (p[2] / cz) <= 1.0)
      return 1;
  }
  return 0;
}

static void pierce(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                   const bb_material* mat, const bb_constants* c, int tine,
                   const double tip_world[3]) {
  const double* Rf = d->xmat + 9 * s->fork_body;
  const double* Ri = d->xmat + 9 * s->food_body;
  const double* ip = d->xpos + 3 * s->food_body;
  const double axis[3] = {Rf[2], Rf[5], Rf[8]};
  if (s->n_inserted == 0 && !s->split) {
    const double row[3] = {Rf[0], Rf[3], Rf[6]};
    double row_item[3];
    rotate_t(Ri, row, row_item);
    if (hypot(row_item[0], row_item[1]) > 1e-6) {
      s->has_split_force = mat->fracture_stress_pa >= 0.0;
      if (s->has_split_force)
        s->split_force_n = mat->fracture_stress_pa * bb_ligament_area_m2(item, row_item);
    }
  }
  if (s->n_inserted == 0) {
    bb_weld_engage(m, d, s);
    s->slot_m = 0.0;
  }
  s->inserted[tine] = 1;
  s->n_inserted++;
  double entry_w[3];
  for (int a = 0; a < 3; a++) entry_w[a] = tip_world[a] - c->puncture_depth_m * axis[a];
  to_body(Ri, entry_w, ip, s->entry_food + 3 * tine);
  rotate_t(Ri, axis, s->axis_food + 3 * tine);
  s->depth_m[tine] = 0.0;
  set_collision(m, s, tine, 0);
}

static void detect_punctures(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                             const bb_material* mat, const bb_constants* c) {
  if (s->any_touching) {
    memset(s->touching, 0, BB_N_TINES);
    s->any_touching = 0;
  }
  const double* Rf = d->xmat + 9 * s->fork_body;
  const double axis[3] = {Rf[2], Rf[5], Rf[8]};
  double axial[BB_N_TINES] = {0.0, 0.0, 0.0, 0.0};
  int hits = 0;
  for (int k = 0; k < d->ncon; k++) {
    const mjContact* con = d->contact + k;
    const int64_t tine = s->pair_tine[con->geom[0] * s->ngeom + con->geom[1]];
    if (tine < 0) continue;
    hits = 1;
    if (s->inserted[tine]) continue;
    s->touching[tine] = 1;
    s->any_touching = 1;
    mjtNum f[6];
    mj_contactForce(m, d, k, f);
    const double* fr = con->frame;
    double fw[3];
    for (int a = 0; a < 3; a++) fw[a] = fr[a] * f[0] + fr[3 + a] * f[1] + fr[6 + a] * f[2];
    axial[tine] += fw[0] * axis[0] + fw[1] * axis[1] + fw[2] * axis[2];
  }
  if (!hits) {
    if (s->any_push) {
      memset(s->push_n, 0, sizeof(double) * BB_N_TINES);
      s->any_push = 0;
    }
    return;
  }
  for (int t = 0; t < BB_N_TINES; t++) s->ever_touched[t] |= s->touching[t];
  const double share = shared_push(d, s, item, axial);
  s->any_push = 0;
  for (int t = 0; t < BB_N_TINES; t++) {
    const double shared = s->touching[t] ? share : 0.0;
    s->push_n[t] = s->touching[t] ? s->push_n[t] + s->push_gain * (shared - s->push_n[t]) : 0.0;
    s->any_push |= s->touching[t];
  }
  int any_pierced = 0;
  for (int t = 0; t < BB_N_TINES; t++) any_pierced |= s->push_n[t] > mat->puncture_force_n;
  if (!any_pierced) return;
  const double* Ri = d->xmat + 9 * s->food_body;
  const double* ip = d->xpos + 3 * s->food_body;
  double tips[BB_N_TINES][3];
  tips_world(d, s, tips);
  for (int t = 0; t < BB_N_TINES; t++) {
    if (!(s->push_n[t] > mat->puncture_force_n)) continue;
    double ahead_w[3], ahead[3], tip[3];
    for (int a = 0; a < 3; a++) ahead_w[a] = tips[t][a] + c->pierce_lookahead_m * axis[a];
    to_body(Ri, ahead_w, ip, ahead);
    if (!bb_contains(item, ahead)) {
      to_body(Ri, tips[t], ip, tip);
      if (!(s->n_soft && over_soft_support(m, d, s, item, c, tip, ahead, ahead_w))) continue;
    }
    pierce(m, d, s, item, mat, c, t, tips[t]);
  }
}

int64_t bb_channel_geometry(const mjData* d, bb_skewer* s, const bb_item* item,
                            const bb_constants* c) {
  const double* Rf = d->xmat + 9 * s->fork_body;
  const double* Ri = d->xmat + 9 * s->food_body;
  const double* fp = d->xpos + 3 * s->fork_body;
  const double* ip = d->xpos + 3 * s->food_body;
  double w[3];
  for (int a = 0; a < 3; a++) w[a] = Ri[a] * Rf[2] + Ri[3 + a] * Rf[5] + Ri[6 + a] * Rf[8];
  int64_t released = 0;
  for (int t = 0; t < BB_N_TINES; t++) {
    s->status[t] = KEEP;
    s->depth_m[t] = 0.0;
    s->inside_m[t] = 0.0;
    s->tip_in[t] = 0;
    if (!s->inserted[t]) continue;
    const double* tf = s->tips_fork + 3 * t;
    double tw[3], tip[3], start[3];
    for (int a = 0; a < 3; a++)
      tw[a] = fp[a] + Rf[3 * a] * tf[0] + Rf[3 * a + 1] * tf[1] + Rf[3 * a + 2] * tf[2] - ip[a];
    for (int a = 0; a < 3; a++) tip[a] = Ri[a] * tw[0] + Ri[3 + a] * tw[1] + Ri[6 + a] * tw[2];
    const double* e = s->entry_food + 3 * t;
    const double* u = s->axis_food + 3 * t;
    double depth = (tip[0] - e[0]) * u[0] + (tip[1] - e[1]) * u[1] + (tip[2] - e[2]) * u[2];
    s->depth_m[t] = depth;
    if (depth < -c->exit_margin_m || depth > c->max_depth_m) {
      s->status[t] = RELEASED;
      released++;
      continue;
    }
    if (depth < 0.0) depth = 0.0;
    for (int a = 0; a < 3; a++) start[a] = tip[a] - depth * w[a];
    double first, last, frac;
    bb_clip(item, start, tip, &first, &last, &frac);
    s->inside_m[t] = frac * depth;
    s->tip_in[t] = (frac > 0.0 && last > 1.0 - 1e-6) ? 1 : 0;
    if (depth > c->entry_settle_m && s->inside_m[t] <= 1e-4) {
      s->status[t] = RELEASED;
      released++;
    }
  }
  return released;
}

static void release(mjData* d, bb_skewer* s, int tine) {
  s->inserted[tine] = 0;
  s->n_inserted--;
  s->depth_m[tine] = 0.0;
  s->inside_m[tine] = 0.0;
  s->ghost[tine] = 1;
  s->any_ghost = 1;
  if (s->n_inserted == 0) d->eq_active[s->eq_id] = 0;
}

/* After the flesh gave way sideways or turned, the channels run where the tines are. */
static void follow_tines(const mjData* d, bb_skewer* s) {
  const double* Rf = d->xmat + 9 * s->fork_body;
  const double* Ri = d->xmat + 9 * s->food_body;
  const double* ip = d->xpos + 3 * s->food_body;
  const double axis[3] = {Rf[2], Rf[5], Rf[8]};
  double tips[BB_N_TINES][3], axis_item[3];
  tips_world(d, s, tips);
  rotate_t(Ri, axis, axis_item);
  for (int t = 0; t < BB_N_TINES; t++) {
    if (!s->inserted[t]) continue;
    double tip[3];
    to_body(Ri, tips[t], ip, tip);
    for (int a = 0; a < 3; a++) {
      s->axis_food[3 * t + a] = axis_item[a];
      s->entry_food[3 * t + a] = tip[a] - s->depth_m[t] * axis_item[a];
    }
  }
}

static void check_split(bb_skewer* s, const bb_material* mat, const bb_constants* c,
                        double axial_n, double across_row_n) {
  if (!s->has_split_force || s->split || s->n_inserted < 2) return;
  int cutting = 0;
  for (int t = 0; t < BB_N_TINES; t++) cutting |= s->inserted[t] && s->tip_in[t];
  const double push = (axial_n > 0.0 && cutting) ? axial_n : 0.0;
  const double opening = push / (2.0 * (c->wedge_tan + mat->friction_steel)) + fabs(across_row_n);
  if (opening > s->split_force_n) {
    s->split = 1;
    s->hold_scale = c->split_hold_fraction;
  }
}

/* Compare the weld's load with what the flesh carries; past a cap the flesh gives way. */
static void yield_hold(mjModel* m, mjData* d, bb_skewer* s, const bb_material* mat,
                       const bb_constants* c) {
  double force[3], torque[3], origin[3];
  bb_weld_wrench(m, d, s, force, torque);
  to_body(d->xmat + 9 * s->fork_body, d->xpos + 3 * s->food_body, d->xpos + 3 * s->fork_body,
          origin);
  const double lateral = hypot(force[0], force[1]);
  const double axial = force[2];
  const double scale = s->hold_scale;
  const double ratio = s->slot_m / c->slot_open_m;
  const double torn = ratio < 1.0 ? ratio : 1.0;
  const double grip_per_m =
      mat->grip_n_per_m * scale * (1.0 - (1.0 - c->slot_grip_fraction) * torn);
  const double ring = mat->friction_steel * mat->skin_tear_force_n * scale;
  double* out = s->hold_out;
  bb_hold_load(s, origin, force, torque, lateral, grip_per_m, ring, mat, scale,
               c->tine_thickness_m, c->bearing_couple_factor, out);
  const double keep_across = out[KEEP_ACROSS], keep_along = out[KEEP_ALONG];
  if (out[TEARS] != 0.0) s->tear_events++;
  if (keep_across < 1.0 || keep_along < 1.0) {
    const double keep[3] = {keep_across, keep_across, keep_along};
    double move[3];
    bb_weld_give_way(m, d, s, keep, move);
    if (keep_across < 1.0) {
      s->slot_m += hypot(move[0], move[1]);
      follow_tines(d, s);
    }
  }
  if (bb_weld_turn_to(m, d, s, out, out + TORQUE_CAPS)) follow_tines(d, s);
  check_split(s, mat, c, axial, force[1]);
}

static void update_hold(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                        const bb_material* mat, const bb_constants* c) {
  if (bb_channel_geometry(d, s, item, c)) {
    for (int t = 0; t < BB_N_TINES; t++)
      if (s->status[t] == RELEASED) release(d, s, t);
    if (!s->n_inserted) return;
  }
  yield_hold(m, d, s, mat, c);
}

void bb_skewer_apply(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                     const bb_material* mat, const bb_constants* c) {
  if (bb_skewer_is_idle(d, s, c)) {
    if (s->any_touching) {
      memset(s->touching, 0, BB_N_TINES);
      s->any_touching = 0;
    }
    if (s->any_ghost) restore_clear_ghosts(m, d, s, item, c, 1);
    return;
  }
  if (s->any_ghost) restore_clear_ghosts(m, d, s, item, c, 0);
  detect_punctures(m, d, s, item, mat, c);
  if (s->n_inserted) update_hold(m, d, s, item, mat, c);
}
