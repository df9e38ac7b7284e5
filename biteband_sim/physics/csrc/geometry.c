/* The item's convex parts as face planes: segment clipping, point containment, and the area of
 * a vertical section (the ligament a row of tines wedges open). Ports of
 * physics/skewer_kernel.py (_clip), physics/skewer.py (_Planes.contains) and
 * foods/base.py (ligament_area_m2, _section_area). */
#include <math.h>
#include <stdlib.h>

#include "hot_loop.h"

void bb_clip(const bb_item* item, const double p0[3], const double p1[3],
             double* first, double* last, double* fraction) {
  const double dx = p1[0] - p0[0], dy = p1[1] - p0[1], dz = p1[2] - p0[2];
  double f = 1.0, l = 0.0, total = 0.0;
  for (int64_t part = 0; part < item->n_parts; part++) {
    double t0 = 0.0, t1 = 1.0;
    int out = 0;
    const double* n = item->normals + 3 * part * item->max_faces;
    const double* off = item->offsets + part * item->max_faces;
    for (int64_t k = 0; k < item->n_faces[part]; k++) {
      const double nx = n[3 * k], ny = n[3 * k + 1], nz = n[3 * k + 2];
      const double denom = nx * dx + ny * dy + nz * dz;
      const double num = off[k] - (nx * p0[0] + ny * p0[1] + nz * p0[2]);
      if (denom < -1e-12) {
        const double t = num / denom;
        if (t > t0) t0 = t;
      } else if (denom > 1e-12) {
        const double t = num / denom;
        if (t < t1) t1 = t;
      } else if (num < 0.0) {
        out = 1;
        break;
      }
    }
    if (!out && t1 > t0) {
      if (t0 < f) f = t0;
      if (t1 > l) l = t1;
      total += t1 - t0;
    }
  }
  *first = f;
  *last = l;
  *fraction = total;
}

int bb_contains(const bb_item* item, const double p[3]) {
  for (int64_t part = 0; part < item->n_parts; part++) {
    const double* n = item->normals + 3 * part * item->max_faces;
    const double* off = item->offsets + part * item->max_faces;
    int inside = 1;
    for (int64_t k = 0; k < item->n_faces[part] && inside; k++) {
      inside = n[3 * k] * p[0] + n[3 * k + 1] * p[1] + n[3 * k + 2] * p[2] <= off[k] + 1e-9;
    }
    if (inside) return 1;
  }
  return 0;
}

typedef struct {
  double angle, u, v;
} bb_polar;

static int by_angle(const void* a, const void* b) {
  const double x = ((const bb_polar*)a)->angle, y = ((const bb_polar*)b)->angle;
  return (x > y) - (x < y);
}

/* Section of one convex part by the plane through the origin with unit `normal`: the
 * polygon's points (edge crossings in the reference's edge order, then vertices on the
 * plane), sorted round their centroid, and the shoelace area. */
static double section_area(const double* v, int64_t nv, const int64_t* faces, int64_t nf,
                           const double normal[3], const double in_plane[3]) {
  const double up[3] = {normal[1] * in_plane[2] - normal[2] * in_plane[1],
                        normal[2] * in_plane[0] - normal[0] * in_plane[2],
                        normal[0] * in_plane[1] - normal[1] * in_plane[0]};
  bb_polar* q = malloc(sizeof(bb_polar) * (size_t)(3 * nf + nv));
  double* s = malloc(sizeof(double) * (size_t)nv);
  if (!q || !s) { free(q); free(s); return 0.0; }
  int64_t n = 0;
  for (int64_t i = 0; i < nv; i++)
    s[i] = v[3 * i] * normal[0] + v[3 * i + 1] * normal[1] + v[3 * i + 2] * normal[2];
  static const int edge[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (int e = 0; e < 3; e++) {
    for (int64_t f = 0; f < nf; f++) {
      const int64_t i = faces[3 * f + edge[e][0]], j = faces[3 * f + edge[e][1]];
      const double a = s[i], b = s[j];
      if (!(a * b < 0.0)) continue;
      const double t = a / (a - b);
      double p[3];
      for (int k = 0; k < 3; k++) p[k] = v[3 * i + k] + t * (v[3 * j + k] - v[3 * i + k]);
      q[n].u = p[0] * in_plane[0] + p[1] * in_plane[1] + p[2] * in_plane[2];
      q[n].v = p[0] * up[0] + p[1] * up[1] + p[2] * up[2];
      n++;
    }
  }
  for (int64_t i = 0; i < nv; i++) {
    if (fabs(s[i]) <= 1e-12) {
      const double* p = v + 3 * i;
      q[n].u = p[0] * in_plane[0] + p[1] * in_plane[1] + p[2] * in_plane[2];
      q[n].v = p[0] * up[0] + p[1] * up[1] + p[2] * up[2];
      n++;
    }
  }
  double area = 0.0;
  if (n >= 3) {
    double cu = 0.0, cv = 0.0;
    for (int64_t i = 0; i < n; i++) { cu += q[i].u; cv += q[i].v; }
    cu /= (double)n;
    cv /= (double)n;
    for (int64_t i = 0; i < n; i++) q[i].angle = atan2(q[i].v - cv, q[i].u - cu);
    qsort(q, (size_t)n, sizeof(bb_polar), by_angle);
    double xy = 0.0, yx = 0.0;
    for (int64_t i = 0; i < n; i++) {
      const int64_t j = (i + 1) % n;
      xy += q[i].u * q[j].v;
      yx += q[i].v * q[j].u;
    }
    area = 0.5 * fabs(xy - yx);
  }
  free(q);
  free(s);
  return area;
}

double bb_ligament_area_m2(const bb_item* item, const double row_dir_item[3]) {
  double d[3] = {row_dir_item[0], row_dir_item[1], 0.0};
  const double norm = sqrt(d[0] * d[0] + d[1] * d[1]);
  if (!(norm > 0.0)) return 0.0;  /* the caller checks for a horizontal component */
  d[0] /= norm;
  d[1] /= norm;
  const double normal[3] = {-d[1], d[0], 0.0};
  double total = 0.0;
  for (int64_t part = 0; part < item->n_parts; part++) {
    const int64_t v0 = item->vert_start[part], f0 = item->face_start[part];
    total += section_area(item->vertices + 3 * v0, item->vert_start[part + 1] - v0,
                          item->faces + 3 * f0, item->face_start[part + 1] - f0, normal, d);
  }
  return total;
}
