/* The per-step hot loop of one attempt, compiled: the skewer model (puncture, hold, release,
 * split), the F/T read and the force-threshold stop around mj_step.
 *
 * A C port of the readable Python reference (physics/skewer.py, physics/hold.py,
 * physics/hold_kernel.py, physics/skewer_kernel.py, scene/ft_sensor.py,
 * control/force_guard.py), operation for operation in the same order; the tests compare the
 * two on recorded states. Python owns every array (numpy); the structs below hold pointers to
 * them and the scalars, and physics/hot_loop.py mirrors them field for field with ctypes. Every
 * field is 8 bytes wide (double, int64_t or a pointer), so the layout has no padding.
 */
#ifndef BITEBAND_HOT_LOOP_H
#define BITEBAND_HOT_LOOP_H

#include <stdint.h>
#include <mujoco/mujoco.h>

#define BB_N_TINES 4
#define BB_N_OUT 13

/* Constants of the model: defined once, in Python, and copied in. */
typedef struct {
  double near_distance_m, puncture_depth_m, ghost_clear_m, pierce_lookahead_m;
  double exit_margin_m, wedge_tan, slot_open_m, slot_grip_fraction, split_hold_fraction;
  double bearing_couple_factor, max_depth_m, tine_length_m, tine_thickness_m;
  double leaf_height_m, entry_settle_m;
} bb_constants;

/* The item: its convex parts' face planes (padded) and, for the split, vertices and faces. */
typedef struct {
  int64_t n_parts, max_faces;
  const double* normals;   /* (n_parts, max_faces, 3) */
  const double* offsets;   /* (n_parts, max_faces) */
  const int64_t* n_faces;  /* (n_parts,) */
  const double* vertices;  /* all parts' vertices, stacked (., 3) */
  const int64_t* faces;    /* all parts' triangles, stacked, indices into their part (., 3) */
  const int64_t* vert_start;  /* (n_parts + 1,) */
  const int64_t* face_start;  /* (n_parts + 1,) */
} bb_item;

/* The flesh (foods/material): what the hold and the puncture read. */
typedef struct {
  double puncture_force_n, grip_n_per_m, friction_steel, skin_tear_force_n, tear_n_per_m;
  double cutting_force_n, fracture_stress_pa;  /* fracture_stress_pa < 0: does not split */
} bb_material;

/* The skewer model of one scene: ids, tables, and its state (arrays owned by Python). */
typedef struct {
  int64_t food_body, fork_body, tool_site, eq_id, food_dof, ngeom;
  int64_t n_food_geoms;
  const int64_t* food_geoms;        /* (n_food_geoms,) */
  const int64_t* base_conaffinity;  /* (n_food_geoms,) */
  const int64_t* pair_tine;         /* (ngeom, ngeom): tine of a food-tine pair, else -1 */
  const int64_t* tine_bits;         /* (4,) */
  int64_t n_soft;
  const int64_t* soft_geoms;        /* (n_soft,) the leaf bed's ellipsoids */
  const double* tips_fork;          /* (4, 3) */
  double push_gain, share_depth_m;
  /* state arrays */
  uint8_t *inserted, *touching, *ever_touched, *ghost;  /* (4,) numpy bool */
  double *entry_food, *axis_food;   /* (4, 3) */
  double *depth_m, *inside_m, *push_n;  /* (4,) */
  int64_t *tip_in, *status;         /* (4,) */
  double* hold_out;                 /* (13,) */
  /* state scalars */
  int64_t n_inserted, any_touching, any_ghost, any_push, split, weld_fresh;
  int64_t has_split_force, tear_events;
  double slot_m, hold_scale, split_force_n;
} bb_skewer;

/* The F/T sensor (tared, weight compensated, noisy) and the force guard's filter. */
typedef struct {
  int64_t force_adr, torque_adr, site, fork_body, n_act;
  const int64_t* act;      /* (n_act,) actuator ids */
  const int64_t* qadr;     /* (n_act,) their joints' qpos addresses */
  double minus_weight[3];  /* -subtree mass * gravity, world [N] */
  double bias[6];
  double noise_std[6];
  int64_t noisy;
  const double* noise;     /* (n_steps, 6) standard normal draws, in draw order */
  /* guard */
  double gain, threshold_n;
  double filtered[6];
  int64_t has_filtered;
  double peak[6];
  double peak_n2;
  int64_t tripped;
} bb_sensor;

/* geometry.c */
void bb_clip(const bb_item* item, const double p0[3], const double p1[3],
             double* first, double* last, double* fraction);
int bb_contains(const bb_item* item, const double p[3]);
double bb_ligament_area_m2(const bb_item* item, const double row_dir_item[3]);

/* hold.c */
void bb_hold_load(const bb_skewer* s, const double origin_fork[3], const double force[3],
                  const double torque_origin[3], double lateral_n, double grip_per_m,
                  double ring_n, const bb_material* mat, double scale, double min_lever_m,
                  double couple_factor, double* out);
void bb_weld_relative_pose(const mjData* d, const bb_skewer* s, double pos[3], double quat[4]);
void bb_weld_engage(mjModel* m, mjData* d, bb_skewer* s);
void bb_weld_wrench(const mjModel* m, mjData* d, bb_skewer* s, double force[3],
                    double torque[3]);
void bb_weld_give_way(mjModel* m, const mjData* d, const bb_skewer* s, const double keep[3],
                      double move[3]);
int bb_weld_turn_to(mjModel* m, const mjData* d, const bb_skewer* s, const double torque[3],
                    const double caps[3]);

/* skewer.c */
int bb_skewer_is_idle(const mjData* d, const bb_skewer* s, const bb_constants* c);
void bb_skewer_apply(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                     const bb_material* mat, const bb_constants* c);
int64_t bb_channel_geometry(const mjData* d, bb_skewer* s, const bb_item* item,
                            const bb_constants* c);

/* sensing.c */
void bb_ft_read(const mjData* d, const bb_sensor* g, int64_t sample, double out[6]);
int bb_guard_update(bb_sensor* g, const double raw[6]);

/* advance.c: the exported entry points */
int64_t bb_advance(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
                   const bb_material* mat, const bb_constants* c, bb_sensor* g,
                   int64_t n_steps, int64_t guarded);
void bb_apply(mjModel* m, mjData* d, bb_skewer* s, const bb_item* item,
              const bb_material* mat, const bb_constants* c);
void bb_read_ft(const mjData* d, const bb_sensor* g, double out[6]);
int64_t bb_struct_sizes(int64_t which);

#endif
