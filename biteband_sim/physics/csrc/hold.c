/* How the flesh holds inserted tines: what it carries (a port of physics/hold_kernel.py) and the
 * fork-item weld that yields at those caps (a port of physics/hold.py's WeldHold). */
#include <math.h>
#include <string.h>

#include "hot_loop.h"

#define R(x, b, a, k) ((x)[9 * (b) + 3 * (a) + (k)])

static double first_min(double a, double b) { return b < a ? b : a; }
static double first_max(double a, double b) { return b > a ? b : a; }

void bb_hold_load(const bb_skewer* s, const double origin_fork[3], const double force[3],
                  const double torque_origin[3], double lateral_n, double grip_per_m,
                  double ring_n, const bb_material* mat, double scale, double min_lever_m,
                  double couple_factor, double* out) {
  const double* tips = s->tips_fork;
  int64_t n = 0;
  double centre = 0.0, mean_inside = 0.0, mx = 0.0, my = 0.0, mz = 0.0;
  for (int t = 0; t < BB_N_TINES; t++) {
    if (!s->inserted[t]) continue;
    n++;
    centre += tips[3 * t];
    mean_inside += s->inside_m[t];
    mx += tips[3 * t];
    my += tips[3 * t + 1];
    mz += tips[3 * t + 2] - (s->depth_m[t] - 0.5 * s->inside_m[t]);
  }
  centre = centre / (double)n;
  mean_inside = mean_inside / (double)n;
  double lateral_cap = 0.0, grip_total = 0.0, bend = 0.0, tilt_y = 0.0, spin = 0.0;
  int64_t tips_cutting = 0;
  for (int t = 0; t < BB_N_TINES; t++) {
    if (!s->inserted[t]) continue;
    const double length = s->inside_m[t];
    const double bearing = (mat->tear_n_per_m * length + mat->skin_tear_force_n) * scale;
    const double grip = grip_per_m * length + ring_n;
    const double lever = fabs(tips[3 * t] - centre);
    lateral_cap += bearing;
    grip_total += grip;
    bend += bearing * length / 4.0;
    tilt_y += grip * lever;
    spin += bearing * lever;
    tips_cutting += s->tip_in[t];
  }
  const double axial_in = grip_total + mat->cutting_force_n * (double)tips_cutting;
  const double lx = origin_fork[0] - mx / (double)n, ly = origin_fork[1] - my / (double)n,
               lz = origin_fork[2] - mz / (double)n;
  const double fx = force[0], fy = force[1], fz = force[2];
  const double tx = torque_origin[0] + (ly * fz - lz * fy);
  const double ty = torque_origin[1] + (lz * fx - lx * fz);
  const double tz = torque_origin[2] + (lx * fy - ly * fx);
  const double couple =
      couple_factor * first_min(fabs(tx), bend) / first_max(mean_inside, min_lever_m);
  const double axial = fz;
  const double cap_axial = (axial > 0.0 ? axial_in : grip_total) +
                           mat->friction_steel * (first_min(lateral_n, lateral_cap) + couple);
  double keep_across = 1.0, keep_along = 1.0, tears = 0.0;
  if (lateral_n > lateral_cap) {
    keep_across = lateral_cap / lateral_n;
    tears = 1.0;
  }
  if (fabs(axial) > cap_axial) keep_along = cap_axial / fabs(axial);
  const double result[BB_N_OUT] = {tx, ty, tz, bend, bend + tilt_y, spin, keep_across,
                                   keep_along, tears, lateral_n, lateral_cap, axial, cap_axial};
  memcpy(out, result, sizeof(result));
}

void bb_weld_relative_pose(const mjData* d, const bb_skewer* s, double pos[3], double quat[4]) {
  const double* fp = d->xpos + 3 * s->fork_body;
  const double* ip = d->xpos + 3 * s->food_body;
  const double dp[3] = {ip[0] - fp[0], ip[1] - fp[1], ip[2] - fp[2]};
  for (int a = 0; a < 3; a++)
    pos[a] = R(d->xmat, s->fork_body, 0, a) * dp[0] + R(d->xmat, s->fork_body, 1, a) * dp[1] +
             R(d->xmat, s->fork_body, 2, a) * dp[2];
  double neg[4];
  mju_negQuat(neg, d->xquat + 4 * s->fork_body);
  mju_mulQuat(quat, neg, d->xquat + 4 * s->food_body);
}

void bb_weld_engage(mjModel* m, mjData* d, bb_skewer* s) {
  double pos[3], quat[4];
  bb_weld_relative_pose(d, s, pos, quat);
  double* eq = m->eq_data + mjNEQDATA * s->eq_id;
  eq[0] = eq[1] = eq[2] = 0.0;
  memcpy(eq + 3, pos, sizeof(pos));
  memcpy(eq + 6, quat, sizeof(quat));
  eq[10] = 1.0;
  d->eq_active[s->eq_id] = 1;
  s->weld_fresh = 1;
}

/* The weld's force and torque on the item in the last step, fork frame. */
void bb_weld_wrench(const mjModel* m, mjData* d, bb_skewer* s, double force[3],
                    double torque[3]) {
  memset(force, 0, 3 * sizeof(double));
  memset(torque, 0, 3 * sizeof(double));
  if (s->weld_fresh) {
    s->weld_fresh = 0;
    return;
  }
  const int n = d->nefc;
  mj_markStack(d);
  mjtNum* vec = mj_stackAllocNum(d, n > 0 ? n : 1);
  mjtNum* res = mj_stackAllocNum(d, m->nv);
  memset(vec, 0, sizeof(mjtNum) * (size_t)(n > 0 ? n : 1));
  int any = 0;
  for (int i = 0; i < n; i++) {
    if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == s->eq_id) {
      vec[i] = d->efc_force[i];
      any = 1;
    }
  }
  if (any) {
    mj_mulJacTVec(m, d, res, vec);
    const double* fw = res + s->food_dof;
    const double* tl = res + s->food_dof + 3;
    double tw[3];
    for (int a = 0; a < 3; a++)  /* free joint: the torque is in the body frame */
      tw[a] = R(d->xmat, s->food_body, a, 0) * tl[0] + R(d->xmat, s->food_body, a, 1) * tl[1] +
              R(d->xmat, s->food_body, a, 2) * tl[2];
    for (int a = 0; a < 3; a++) {
      force[a] = R(d->xmat, s->fork_body, 0, a) * fw[0] + R(d->xmat, s->fork_body, 1, a) * fw[1] +
                 R(d->xmat, s->fork_body, 2, a) * fw[2];
      torque[a] = R(d->xmat, s->fork_body, 0, a) * tw[0] +
                  R(d->xmat, s->fork_body, 1, a) * tw[1] + R(d->xmat, s->fork_body, 2, a) * tw[2];
    }
  }
  mj_freeStack(d);
}

void bb_weld_give_way(mjModel* m, const mjData* d, const bb_skewer* s, const double keep[3],
                      double move[3]) {
  double* eq = m->eq_data + mjNEQDATA * s->eq_id;
  double pos[3], quat[4];
  bb_weld_relative_pose(d, s, pos, quat);
  for (int a = 0; a < 3; a++) {
    move[a] = (pos[a] - eq[3 + a]) * (1.0 - keep[a]);
    eq[3 + a] += move[a];
  }
}

int bb_weld_turn_to(mjModel* m, const mjData* d, const bb_skewer* s, const double torque[3],
                    const double caps[3]) {
  int over[3], any = 0;
  for (int a = 0; a < 3; a++) {
    over[a] = fabs(torque[a]) > caps[a];
    any |= over[a];
  }
  if (!any) return 0;
  double* eq = m->eq_data + mjNEQDATA * s->eq_id;
  double pos[3], quat[4], neg[4], offset[4], v[3], step[3];
  bb_weld_relative_pose(d, s, pos, quat);
  mju_negQuat(neg, eq + 6);
  mju_mulQuat(offset, quat, neg);
  mju_quat2Vel(v, offset, 1.0);
  for (int a = 0; a < 3; a++) {
    const double keep = over[a] ? caps[a] / first_max(fabs(torque[a]), 1e-12) : 1.0;
    step[a] = v[a] * (1.0 - keep);
  }
  const double angle = sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
  if (angle > 0.0) {
    const double axis[3] = {step[0] / angle, step[1] / angle, step[2] / angle};
    double turn[4], rest[4], out[4];
    mju_axisAngle2Quat(turn, axis, angle);
    memcpy(rest, eq + 6, sizeof(rest));
    mju_mulQuat(out, turn, rest);
    mju_normalize4(out);
    memcpy(eq + 6, out, sizeof(out));
  }
  return 1;
}
