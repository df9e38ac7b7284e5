/* The F/T sensor's tared, weight-compensated reading (a port of scene/ft_sensor.py's read) and
 * the force guard's filter and trip test (a port of control/force_guard.py's update). */
#include <string.h>

#include "hot_loop.h"

void bb_ft_read(const mjData* d, const bb_sensor* g, int64_t sample, double out[6]) {
  for (int a = 0; a < 3; a++) {
    out[a] = d->sensordata[g->force_adr + a];
    out[3 + a] = d->sensordata[g->torque_adr + a];
  }
  if (g->noisy) {
    const double* z = g->noise + 6 * sample;
    for (int a = 0; a < 6; a++) out[a] += z[a] * g->noise_std[a];
  }
  const double* Rs = d->site_xmat + 9 * g->site;
  const double* com = d->subtree_com + 3 * g->fork_body;
  const double* sp = d->site_xpos + 3 * g->site;
  const double lx = com[0] - sp[0], ly = com[1] - sp[1], lz = com[2] - sp[2];
  const double wx = g->minus_weight[0], wy = g->minus_weight[1], wz = g->minus_weight[2];
  const double moment[3] = {ly * wz - lz * wy, lz * wx - lx * wz, lx * wy - ly * wx};
  for (int j = 0; j < 3; j++) {
    const double weight = wx * Rs[j] + wy * Rs[3 + j] + wz * Rs[6 + j];
    const double lever = moment[0] * Rs[j] + moment[1] * Rs[3 + j] + moment[2] * Rs[6 + j];
    out[j] = out[j] - weight - g->bias[j];
    out[3 + j] = out[3 + j] - lever - g->bias[3 + j];
  }
}

int bb_guard_update(bb_sensor* g, const double raw[6]) {
  if (!g->has_filtered) {
    memcpy(g->filtered, raw, sizeof(g->filtered));
    g->has_filtered = 1;
  } else {
    for (int a = 0; a < 6; a++) g->filtered[a] += g->gain * (raw[a] - g->filtered[a]);
  }
  const double* w = g->filtered;
  const double f2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  if (f2 > g->peak_n2) {
    memcpy(g->peak, w, sizeof(g->peak));
    g->peak_n2 = f2;
  }
  if (!g->tripped && f2 >= g->threshold_n * g->threshold_n) {
    g->tripped = 1;
    return 1;
  }
  return 0;
}
