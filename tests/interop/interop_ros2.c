/* Cyclone DDS reader of sightline-sim --ros2 (C; the ROS 2 types from this directory's own
 * ros2_msgs.idl, written from the Jazzy .msg files, and sightline/state from idl/sightline.idl).
 *   interop_ros2 DOMAIN NS ID HZ SECONDS
 * Subscribes to sightline/state and to the ROS 2 topics of vehicle ID (rt/NS/ID/odom, rt/tf,
 * rt/tf_static, rt/NS/ID/wrench, rt/NS/ID/task, rt/clock, rt/NS/ID/markers), reads them for
 * SECONDS once the first state and odometry arrived, and checks every ROS message against the
 * native state of the same step (matched by stamp: |stamp - t| < 0.25 ms; a ROS message waits
 * until the native stream has passed its stamp. The task array has no header: it is matched by
 * its seven values, exactly, preferring the steps that have an odometry message):
 *   1. every topic delivered (odom, tf, wrench, task, clock >= SECONDS*HZ/2 matched, markers
 *      >= SECONDS*min(HZ,10)/2 arrays); the DDS type names, of our topics and of the remote
 *      writers (DCPSPublication: topic, type, reliability and durability of every writer);
 *   2. frame ids; 3. odom/tf pose == native, twist = (R^T v, body_rates), |q| = 1, z = 0.58;
 *   4. wrench and task == native, task layout; 5. stamps (= sim time to the ns, odom strictly
 *      increasing and decimated to 1/HZ, clock nondecreasing and on a step);
 *   6. a late joiner (second participant, TRANSIENT_LOCAL) gets rt/tf_static within 5 s;
 *   7. markers: orbit arc, line of sight (and its e_pt colour), target, altitude plane.
 * Exit 0 on success, 1 on a failed check, 2 on a timeout (no state or no odometry within 20 s).
 * Every wait is bounded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "ros2_msgs.h"
#include "sightline.h"

typedef nav_msgs_msg_dds__Odometry_ Odometry;
typedef tf2_msgs_msg_dds__TFMessage_ TFMessage;
typedef geometry_msgs_msg_dds__TransformStamped_ TransformStamped;
typedef geometry_msgs_msg_dds__WrenchStamped_ WrenchStamped;
typedef std_msgs_msg_dds__Float64MultiArray_ Float64MultiArray;
typedef rosgraph_msgs_msg_dds__Clock_ Clock;
typedef visualization_msgs_msg_dds__MarkerArray_ MarkerArray;
typedef visualization_msgs_msg_dds__Marker_ Marker;
typedef builtin_interfaces_msg_dds__Time_ Time;

#define BATCH 64
#define RING 8192                 /* native states kept (8.2 s at 1 kHz) */
#define PENDING_MAX 20000         /* ROS messages waiting for the native stream */
#define STAMP_TOL 0.25e-3         /* a ROS stamp and the t of its step: < dt/4 */
#define CLOCK_TOL 0.5e-3          /* a clock value and the t of a step */
#define UNMATCHED_MAX_FRACTION 0.05
#define ARC_POINTS 65
#define ORBIT_RADIUS 0.9          /* the default scenario */
#define ORBIT_ALTITUDE 0.58

#define INTEROP_NAME "interop_ros2"
#include "interop_util.h"

/* ---- the native stream: a ring of the last RING steps, indexed by seq ---- */
typedef struct {
  int valid;
  unsigned long long seq;
  double t;
  double p[3], v[3], q[4] /* w, x, y, z */, w[3], thrust, torque[3];
  double task[7]; /* e_pt, e_z, mu_z, mu_yaw, mu_pitch, rho, s3 */
  double target[3], altitude;
} Native;
static Native ring[RING];
static long native_count = 0;
static double nat_first_t = 0, nat_last_t = 0, nat_first_wall = 0;
static Native nat_last;

static void v3(double out[3], const sightline_Vector3* v) {
  out[0] = v->x;
  out[1] = v->y;
  out[2] = v->z;
}

static void add_native(const sightline_VehicleState* s) {
  Native* n = &ring[s->seq % RING];
  n->valid = 1;
  n->seq = s->seq;
  n->t = s->t;
  v3(n->p, &s->position);
  v3(n->v, &s->velocity);
  n->q[0] = s->attitude.w;
  n->q[1] = s->attitude.x;
  n->q[2] = s->attitude.y;
  n->q[3] = s->attitude.z;
  v3(n->w, &s->body_rates);
  n->thrust = s->thrust;
  v3(n->torque, &s->torque);
  n->task[0] = s->e_pt;
  n->task[1] = s->e_z;
  n->task[2] = s->mu_z;
  n->task[3] = s->mu_yaw;
  n->task[4] = s->mu_pitch;
  n->task[5] = s->rho;
  n->task[6] = s->s3;
  v3(n->target, &s->task.target);
  n->altitude = s->task.altitude;
  if (native_count == 0) {
    nat_first_t = s->t;
    nat_first_wall = now_s();
  }
  if (native_count == 0 || s->t > nat_last_t) nat_last_t = s->t;
  nat_last = *n;
  ++native_count;
}

/* The native state of the step whose t is within tol of `stamp` (t = 0.001 seq in the default
 * scenario: look there first, then anywhere in the ring). */
static const Native* find_native(double stamp, double tol) {
  const long long guess = llround(stamp * 1000.0);
  for (long long s = guess - 1; s <= guess + 1; ++s) {
    if (s < 0) continue;
    const Native* n = &ring[(unsigned long long)s % RING];
    if (n->valid && n->seq == (unsigned long long)s && fabs(n->t - stamp) < tol) return n;
  }
  const Native* best = NULL;
  for (int i = 0; i < RING; ++i)
    if (ring[i].valid && fabs(ring[i].t - stamp) < tol && (!best || fabs(ring[i].t - stamp) < fabs(best->t - stamp)))
      best = &ring[i];
  return best;
}

/* ---- ROS messages, copied, waiting to be matched with their step ---- */
enum { T_ODOM, T_TF, T_WRENCH, T_TASK, T_CLOCK, T_MARKER, T_COUNT };
static const char* topic_label[T_COUNT] = {"odom", "tf", "wrench", "task", "clock", "markers"};

typedef struct {
  int topic;
  int sub;        /* markers: the marker id */
  long long ns;   /* the stamp in ns */
  double stamp;   /* the stamp in s */
  double v[16];
  double* pts;    /* the arc's points (x, y, z), ARC_POINTS of them */
} Rec;
static Rec* pending = NULL;
static int n_pending = 0;

typedef struct {
  long received;   /* messages (markers: arrays) */
  long matched;    /* records matched with a native step */
  long unmatched;  /* within the native stream but no step of that stamp */
  long early;      /* before the first native state */
  long late;       /* after the last native state (at the end) */
  double max_stamp_err_ns;
} TopicStats;
static TopicStats stats[T_COUNT];

/* maxima of the numeric comparisons */
static double max_twist_rel = 0, max_q_norm_err = 0, max_z_err = 0, max_color_err = 0, max_arc_z_err = 0,
              max_arc_spread = 0, max_arc_radius_err = 0, max_clock_err = 0;

static long long stamp_ns(const Time* t) { return (long long)t->sec * 1000000000LL + (long long)t->nanosec; }
static double stamp_s(const Time* t) { return (double)t->sec + 1e-9 * (double)t->nanosec; }

static Rec* new_rec(int topic, const Time* stamp) {
  if (n_pending >= PENDING_MAX) return NULL;
  Rec* r = &pending[n_pending++];
  memset(r, 0, sizeof *r);
  r->topic = topic;
  r->ns = stamp_ns(stamp);
  r->stamp = stamp_s(stamp);
  CHECK(stamp->nanosec < 1000000000u, "%s: nanosec %u >= 1e9", topic_label[topic], stamp->nanosec);
  return r;
}

/* e_pt -> the GUI's colour (r, g, b, a). */
static void ept_color(double e_pt, double c[4]) {
  double e = e_pt / 0.5;
  if (e < 0) e = 0;
  if (e > 1) e = 1;
  if (e < 0.5) {
    c[0] = 0.30 + 1.4 * e;
    c[1] = 0.95;
    c[2] = 0.35 - 0.3 * e;
  } else {
    c[0] = 1.0;
    c[1] = 0.95 - 1.1 * (e - 0.5);
    c[2] = 0.20;
  }
  c[3] = 1.0;
}

/* R^T v, R the rotation of the unit quaternion q = (w, x, y, z) (body -> world). */
static void rotate_to_body(const double q[4], const double v[3], double b[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - w * z), r02 = 2 * (x * z + w * y);
  const double r10 = 2 * (x * y + w * z), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - w * x);
  const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  b[0] = r00 * v[0] + r10 * v[1] + r20 * v[2];
  b[1] = r01 * v[0] + r11 * v[1] + r21 * v[2];
  b[2] = r02 * v[0] + r12 * v[1] + r22 * v[2];
}

static int eq3(const double a[3], const double b[3]) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

/* The checks of one record against the native state of its step. */
static void check_against(const Rec* r, const Native* n) {
  TopicStats* st = &stats[r->topic];
  const double err_ns = fabs((double)(r->ns - llround(n->t * 1e9)));
  if (err_ns > st->max_stamp_err_ns) st->max_stamp_err_ns = err_ns;
  if (r->topic != T_CLOCK)
    CHECK(err_ns <= 1.0, "%s: stamp %lld ns is not the sim time %.9f of its step (seq %llu)", topic_label[r->topic],
          r->ns, n->t, n->seq);
  const double* v = r->v;
  const double q_ros[4] = {n->q[1], n->q[2], n->q[3], n->q[0]}; /* x, y, z, w */
  switch (r->topic) {
    case T_ODOM: {
      CHECK(eq3(v, n->p), "odom t=%.3f: position (%.17g, %.17g, %.17g) != native (%.17g, %.17g, %.17g)", n->t, v[0],
            v[1], v[2], n->p[0], n->p[1], n->p[2]);
      CHECK(v[3] == q_ros[0] && v[4] == q_ros[1] && v[5] == q_ros[2] && v[6] == q_ros[3],
            "odom t=%.3f: orientation (x %.17g, y %.17g, z %.17g, w %.17g) != native (w %.17g, x %.17g, y %.17g, z %.17g)",
            n->t, v[3], v[4], v[5], v[6], n->q[0], n->q[1], n->q[2], n->q[3]);
      double b[3];
      rotate_to_body(n->q, n->v, b);
      const double vn = sqrt(n->v[0] * n->v[0] + n->v[1] * n->v[1] + n->v[2] * n->v[2]);
      const double d = sqrt((v[7] - b[0]) * (v[7] - b[0]) + (v[8] - b[1]) * (v[8] - b[1]) + (v[9] - b[2]) * (v[9] - b[2]));
      const double rel = d / (vn + 1e-12);
      if (rel > max_twist_rel) max_twist_rel = rel;
      CHECK(rel < 1e-12, "odom t=%.3f: twist.linear (%.17g, %.17g, %.17g) != R^T v (%.17g, %.17g, %.17g)", n->t, v[7],
            v[8], v[9], b[0], b[1], b[2]);
      CHECK(eq3(v + 10, n->w), "odom t=%.3f: twist.angular (%.17g, %.17g, %.17g) != body_rates (%.17g, %.17g, %.17g)",
            n->t, v[10], v[11], v[12], n->w[0], n->w[1], n->w[2]);
      break;
    }
    case T_TF:
      CHECK(eq3(v, n->p), "tf t=%.3f: translation (%.17g, %.17g, %.17g) != native position", n->t, v[0], v[1], v[2]);
      CHECK(v[3] == q_ros[0] && v[4] == q_ros[1] && v[5] == q_ros[2] && v[6] == q_ros[3],
            "tf t=%.3f: rotation (x %.17g, y %.17g, z %.17g, w %.17g) != native attitude", n->t, v[3], v[4], v[5], v[6]);
      break;
    case T_WRENCH: {
      const double f[3] = {0.0, 0.0, n->thrust};
      CHECK(eq3(v, f), "wrench t=%.3f: force (%.17g, %.17g, %.17g) != (0, 0, thrust %.17g)", n->t, v[0], v[1], v[2],
            n->thrust);
      CHECK(eq3(v + 3, n->torque), "wrench t=%.3f: torque (%.17g, %.17g, %.17g) != native (%.17g, %.17g, %.17g)", n->t,
            v[3], v[4], v[5], n->torque[0], n->torque[1], n->torque[2]);
      break;
    }
    case T_CLOCK:
      if (fabs(r->stamp - n->t) > max_clock_err) max_clock_err = fabs(r->stamp - n->t);
      break;
    case T_MARKER:
      if (r->sub == 0) { /* orbit arc */
        const double* p = r->pts;
        double rmin = INFINITY, rmax = -INFINITY, zerr = 0;
        for (int i = 0; i < ARC_POINTS; ++i) {
          const double ez = fabs(p[3 * i + 2] - n->altitude);
          if (ez > zerr) zerr = ez;
          const double rr = hypot(p[3 * i] - n->target[0], p[3 * i + 1] - n->target[1]);
          if (rr < rmin) rmin = rr;
          if (rr > rmax) rmax = rr;
        }
        if (zerr > max_arc_z_err) max_arc_z_err = zerr;
        CHECK(zerr <= 1e-9, "markers t=%.3f: arc point off z = altitude %.17g by %.3g", n->t, n->altitude, zerr);
        if (rmax - rmin > max_arc_spread) max_arc_spread = rmax - rmin;
        CHECK(rmax - rmin < 1e-9, "markers t=%.3f: arc radii spread %.3g (not a circle about the target)", n->t,
              rmax - rmin);
        const double rv = hypot(n->p[0] - n->target[0], n->p[1] - n->target[1]);
        const double rerr = fmax(fabs(0.5 * (rmin + rmax) - rv), fabs(0.5 * (rmin + rmax) - ORBIT_RADIUS));
        if (rerr > max_arc_radius_err) max_arc_radius_err = rerr;
        CHECK(fabs(0.5 * (rmin + rmax) - rv) < 1e-6, "markers t=%.3f: arc radius %.12f != vehicle's horizontal distance %.12f",
              n->t, 0.5 * (rmin + rmax), rv);
        CHECK(fabs(0.5 * (rmin + rmax) - ORBIT_RADIUS) < 1e-6, "markers t=%.3f: arc radius %.12f != %.1f", n->t,
              0.5 * (rmin + rmax), ORBIT_RADIUS);
      } else if (r->sub == 1) { /* line of sight */
        CHECK(eq3(v, n->p), "markers t=%.3f: line of sight starts at (%.17g, %.17g, %.17g), not the vehicle", n->t, v[0],
              v[1], v[2]);
        CHECK(eq3(v + 3, n->target), "markers t=%.3f: line of sight ends at (%.17g, %.17g, %.17g), not the target", n->t,
              v[3], v[4], v[5]);
        double c[4];
        ept_color(n->task[0], c);
        for (int i = 0; i < 4; ++i) {
          const double e = fabs(v[6 + i] - c[i]);
          if (e > max_color_err) max_color_err = e;
        }
        CHECK(fabs(v[6] - c[0]) <= 1e-6 && fabs(v[7] - c[1]) <= 1e-6 && fabs(v[8] - c[2]) <= 1e-6 &&
                  fabs(v[9] - c[3]) <= 1e-6,
              "markers t=%.3f: line-of-sight colour (%.7g, %.7g, %.7g, %.7g) != e_pt %.3g's (%.7g, %.7g, %.7g, %.7g)",
              n->t, v[6], v[7], v[8], v[9], n->task[0], c[0], c[1], c[2], c[3]);
      } else if (r->sub == 2) { /* target */
        CHECK(eq3(v, n->target), "markers t=%.3f: target sphere at (%.17g, %.17g, %.17g), target (%.17g, %.17g, %.17g)",
              n->t, v[0], v[1], v[2], n->target[0], n->target[1], n->target[2]);
      } else if (r->sub == 3) { /* altitude plane */
        const double c[3] = {n->target[0], n->target[1], n->altitude};
        CHECK(eq3(v, c), "markers t=%.3f: plane at (%.17g, %.17g, %.17g), not (target.x, target.y, altitude)", n->t, v[0],
              v[1], v[2]);
        CHECK(v[3] == 0 && v[4] == 0 && v[5] == 0 && v[6] == 1, "markers t=%.3f: plane orientation (%g, %g, %g, %g) not identity",
              n->t, v[3], v[4], v[5], v[6]);
      }
      break;
  }
}

/* Matches and checks a record if it can be (final: the stream is over). Returns 1 when done. */
static int resolve(Rec* r, int final, int force) {
  TopicStats* st = &stats[r->topic];
  const double tol = r->topic == T_CLOCK ? CLOCK_TOL : STAMP_TOL;
  if (native_count == 0) {
    if (!final && !force) return 0;
    ++st->unmatched;
    return 1;
  }
  if (r->stamp < nat_first_t - tol) {
    ++st->early;
    return 1;
  }
  if (r->stamp > nat_last_t + tol && !final && !force) return 0; /* its step has not arrived yet */
  const Native* n = find_native(r->stamp, tol);
  if (n) {
    ++st->matched;
    check_against(r, n);
  } else if (final && r->stamp > nat_last_t + tol && r->stamp < nat_last_t + 1.0) {
    ++st->late;
  } else {
    if (st->unmatched < 5)
      fprintf(stderr, "interop_ros2: %s stamp %.9f: no native state of that step (native %.3f .. %.3f)\n",
              topic_label[r->topic], r->stamp, nat_first_t, nat_last_t);
    ++st->unmatched;
  }
  return 1;
}

/* Float64MultiArray has no header: a task array is matched with the step whose seven values it
 * carries, exactly: the earliest such step after the previous array's among the steps that have
 * an odometry message (task and odom are published for the same steps), else any such step. It
 * waits 0.3 s after its arrival (its step is in the ring by then); r->stamp holds its arrival. */
static double last_task_t = -1;
static long task_on_odom_step = 0;
static double* odom_stamps = NULL;
static long n_odom_stamps = 0, cap_odom_stamps = 0;
static int on_odom_step(double t) {
  for (long i = n_odom_stamps - 1; i >= 0; --i) {
    if (fabs(odom_stamps[i] - t) < STAMP_TOL) return 1;
    if (odom_stamps[i] < t - 1.0) break;
  }
  return 0;
}
static int resolve_task(Rec* r, int final, int force) {
  TopicStats* st = &stats[T_TASK];
  if (!final && !force && now_s() - r->stamp < 0.3) return 0;
  const Native *best_odom = NULL, *best = NULL, *any = NULL;
  for (int i = 0; i < RING; ++i) {
    const Native* n = &ring[i];
    if (!n->valid) continue;
    int same = 1;
    for (int j = 0; j < 7 && same; ++j) same = n->task[j] == r->v[j];
    if (!same) continue;
    if (!any || n->t < any->t) any = n;
    if (n->t > last_task_t && (!best || n->t < best->t)) best = n;
    if (n->t > last_task_t && (!best_odom || n->t < best_odom->t) && on_odom_step(n->t)) best_odom = n;
  }
  if (best_odom) best = best_odom;
  if (!best) best = any;
  if (best) {
    ++st->matched;
    last_task_t = best->t;
    if (best == best_odom) ++task_on_odom_step;
  } else if (native_count == 0 || r->stamp < nat_first_wall + 0.05) {
    ++st->early; /* arrived before the native stream */
  } else if (final && now_s() - r->stamp < 0.3) {
    ++st->late;
  } else {
    if (st->unmatched < 5)
      fprintf(stderr, "interop_ros2: task [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]: the values of no native step\n",
              r->v[0], r->v[1], r->v[2], r->v[3], r->v[4], r->v[5], r->v[6]);
    ++st->unmatched;
  }
  return 1;
}

static int resolve_any(Rec* r, int final, int force) {
  return r->topic == T_TASK ? resolve_task(r, final, force) : resolve(r, final, force);
}

static void resolve_all(int final) {
  int k = 0;
  for (int i = 0; i < n_pending; ++i) {
    if (resolve_any(&pending[i], final, 0)) {
      free(pending[i].pts);
      pending[i].pts = NULL;
    } else {
      pending[k++] = pending[i];
    }
  }
  n_pending = k;
  if (n_pending >= PENDING_MAX - 1000) { /* the native stream stalls: resolve the oldest */
    for (int i = 0; i < 1000; ++i) {
      resolve_any(&pending[i], 0, 1);
      free(pending[i].pts);
    }
    memmove(pending, pending + 1000, (size_t)(n_pending - 1000) * sizeof *pending);
    n_pending -= 1000;
  }
}

/* ---- the per-topic handlers (checks that need no native state, then a record) ---- */
static const char* g_vehicle;
static char g_base_link[300], g_target_frame[300];
static long long last_odom_ns = -1, last_clock_ns = -1;

static void handle_odom(const Odometry* m) {
  ++stats[T_ODOM].received;
  CHECK(strcmp(m->header.frame_id, "world") == 0, "odom: frame_id '%s', not 'world'", m->header.frame_id);
  CHECK(strcmp(m->child_frame_id, g_base_link) == 0, "odom: child_frame_id '%s', not '%s'", m->child_frame_id,
        g_base_link);
  int cov_zero = 1;
  for (int i = 0; i < 36; ++i) cov_zero = cov_zero && m->pose.covariance[i] == 0 && m->twist.covariance[i] == 0;
  CHECK(cov_zero, "odom: covariances not zero");
  const geometry_msgs_msg_dds__Quaternion_* q = &m->pose.pose.orientation;
  const double qn = fabs(q->x * q->x + q->y * q->y + q->z * q->z + q->w * q->w - 1.0);
  if (qn > max_q_norm_err) max_q_norm_err = qn;
  CHECK(qn < 1e-9, "odom: |q|^2 - 1 = %.3g (layout?)", qn);
  const double ze = fabs(m->pose.pose.position.z - ORBIT_ALTITUDE);
  if (ze > max_z_err) max_z_err = ze;
  CHECK(ze < 1e-6, "odom: z = %.9f, not %.2f (layout?)", m->pose.pose.position.z, ORBIT_ALTITUDE);
  const long long ns = stamp_ns(&m->header.stamp);
  CHECK(ns > last_odom_ns, "odom: stamp %lld ns after %lld ns", ns, last_odom_ns);
  last_odom_ns = ns;
  if (n_odom_stamps == cap_odom_stamps) {
    cap_odom_stamps = cap_odom_stamps ? 2 * cap_odom_stamps : 4096;
    odom_stamps = realloc(odom_stamps, (size_t)cap_odom_stamps * sizeof *odom_stamps);
  }
  odom_stamps[n_odom_stamps++] = stamp_s(&m->header.stamp);
  Rec* r = new_rec(T_ODOM, &m->header.stamp);
  if (!r) return;
  const double v[13] = {m->pose.pose.position.x, m->pose.pose.position.y, m->pose.pose.position.z, q->x, q->y, q->z, q->w,
                        m->twist.twist.linear.x, m->twist.twist.linear.y, m->twist.twist.linear.z,
                        m->twist.twist.angular.x, m->twist.twist.angular.y, m->twist.twist.angular.z};
  memcpy(r->v, v, sizeof v);
}

static void handle_tf(const TFMessage* m) {
  ++stats[T_TF].received;
  CHECK(m->transforms._length == 1, "tf: %u transforms, not 1", m->transforms._length);
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const TransformStamped* t = &m->transforms._buffer[i];
    CHECK(strcmp(t->header.frame_id, "world") == 0, "tf: frame_id '%s', not 'world'", t->header.frame_id);
    CHECK(strcmp(t->child_frame_id, g_base_link) == 0, "tf: child_frame_id '%s', not '%s'", t->child_frame_id,
          g_base_link);
    Rec* r = new_rec(T_TF, &t->header.stamp);
    if (!r) return;
    const double v[7] = {t->transform.translation.x, t->transform.translation.y, t->transform.translation.z,
                         t->transform.rotation.x,    t->transform.rotation.y,    t->transform.rotation.z,
                         t->transform.rotation.w};
    memcpy(r->v, v, sizeof v);
  }
}

static void handle_wrench(const WrenchStamped* m) {
  ++stats[T_WRENCH].received;
  CHECK(strcmp(m->header.frame_id, g_base_link) == 0, "wrench: frame_id '%s', not '%s'", m->header.frame_id,
        g_base_link);
  Rec* r = new_rec(T_WRENCH, &m->header.stamp);
  if (!r) return;
  const double v[6] = {m->wrench.force.x,  m->wrench.force.y,  m->wrench.force.z,
                       m->wrench.torque.x, m->wrench.torque.y, m->wrench.torque.z};
  memcpy(r->v, v, sizeof v);
}

/* The task array has no header: its step is found by its values (resolve_task). */
static void handle_task(const Float64MultiArray* m) {
  ++stats[T_TASK].received;
  const std_msgs_msg_dds__MultiArrayLayout_* l = &m->layout;
  CHECK(l->dim._length == 1, "task: %u layout dims, not 1", l->dim._length);
  if (l->dim._length >= 1) {
    CHECK(strcmp(l->dim._buffer[0].label, "e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3") == 0, "task: label '%s'",
          l->dim._buffer[0].label);
    CHECK(l->dim._buffer[0].size == 7 && l->dim._buffer[0].stride == 7, "task: size %u stride %u, not 7 7",
          l->dim._buffer[0].size, l->dim._buffer[0].stride);
  }
  CHECK(l->data_offset == 0, "task: data_offset %u", l->data_offset);
  CHECK(m->data._length == 7, "task: %u values, not 7", m->data._length);
  if (m->data._length != 7 || n_pending >= PENDING_MAX) return;
  Rec* r = &pending[n_pending++];
  memset(r, 0, sizeof *r);
  r->topic = T_TASK;
  r->stamp = now_s(); /* its arrival; its step is found by its values */
  memcpy(r->v, m->data._buffer, 7 * sizeof(double));
}

static void handle_clock(const Clock* m) {
  ++stats[T_CLOCK].received;
  const long long ns = stamp_ns(&m->clock);
  CHECK(ns >= last_clock_ns, "clock: %lld ns after %lld ns", ns, last_clock_ns);
  last_clock_ns = ns;
  (void)new_rec(T_CLOCK, &m->clock);
}

static long marker_full = 0, marker_los_only = 0;
static double marker_first_wall = -1, marker_full_first_wall = -1, last_full_stamp = -1, max_full_gap = 0;
static double los_first_stamp = -1, los_last_stamp = -1;
static long los_count = 0;

static void handle_markers(const MarkerArray* m) {
  ++stats[T_MARKER].received;
  if (marker_first_wall < 0) marker_first_wall = now_s();
  int seen[4] = {0, 0, 0, 0}, other = 0;
  for (uint32_t i = 0; i < m->markers._length; ++i) {
    const Marker* k = &m->markers._buffer[i];
    CHECK(strcmp(k->header.frame_id, "world") == 0, "markers: id %d frame_id '%s', not 'world'", k->id,
          k->header.frame_id);
    CHECK(strcmp(k->ns, g_vehicle) == 0, "markers: id %d ns '%s', not '%s'", k->id, k->ns, g_vehicle);
    CHECK(k->action == visualization_msgs_msg_Marker_Constants_ADD, "markers: id %d action %d, not ADD", k->id,
          k->action);
    if (k->id < 0 || k->id > 3) {
      ++other;
      continue;
    }
    ++seen[k->id];
    static const int want_type[4] = {visualization_msgs_msg_Marker_Constants_LINE_STRIP,
                                     visualization_msgs_msg_Marker_Constants_LINE_STRIP,
                                     visualization_msgs_msg_Marker_Constants_SPHERE,
                                     visualization_msgs_msg_Marker_Constants_CYLINDER};
    CHECK(k->type == want_type[k->id], "markers: id %d type %d, not %d", k->id, k->type, want_type[k->id]);
    const double st = stamp_s(&k->header.stamp);
    if (k->id == 0) {
      CHECK(k->points._length == ARC_POINTS, "markers: arc has %u points, not %d", k->points._length, ARC_POINTS);
      if (k->points._length != ARC_POINTS) continue;
      const geometry_msgs_msg_dds__Point_ *a = &k->points._buffer[0], *b = &k->points._buffer[ARC_POINTS - 1];
      CHECK(fabs(a->x - b->x) <= 1e-9 && fabs(a->y - b->y) <= 1e-9 && fabs(a->z - b->z) <= 1e-9,
            "markers: arc not closed: first (%.17g, %.17g, %.17g), last (%.17g, %.17g, %.17g)", a->x, a->y, a->z, b->x,
            b->y, b->z);
      Rec* r = new_rec(T_MARKER, &k->header.stamp);
      if (!r) continue;
      r->sub = 0;
      r->pts = malloc(3 * ARC_POINTS * sizeof(double));
      for (int j = 0; j < ARC_POINTS; ++j) {
        r->pts[3 * j] = k->points._buffer[j].x;
        r->pts[3 * j + 1] = k->points._buffer[j].y;
        r->pts[3 * j + 2] = k->points._buffer[j].z;
      }
    } else if (k->id == 1) {
      CHECK(k->points._length == 2, "markers: line of sight has %u points, not 2", k->points._length);
      if (los_first_stamp < 0) los_first_stamp = st;
      los_last_stamp = st;
      ++los_count;
      if (k->points._length != 2) continue;
      Rec* r = new_rec(T_MARKER, &k->header.stamp);
      if (!r) continue;
      r->sub = 1;
      const double v[10] = {k->points._buffer[0].x, k->points._buffer[0].y, k->points._buffer[0].z,
                            k->points._buffer[1].x, k->points._buffer[1].y, k->points._buffer[1].z,
                            k->color.r,             k->color.g,             k->color.b,
                            k->color.a};
      memcpy(r->v, v, sizeof v);
    } else {
      Rec* r = new_rec(T_MARKER, &k->header.stamp);
      if (!r) continue;
      r->sub = k->id;
      const double v[7] = {k->pose.position.x,    k->pose.position.y,    k->pose.position.z,   k->pose.orientation.x,
                           k->pose.orientation.y, k->pose.orientation.z, k->pose.orientation.w};
      memcpy(r->v, v, sizeof v);
    }
  }
  const int full = seen[0] == 1 && seen[1] == 1 && seen[2] == 1 && seen[3] == 1 && other == 0 &&
                   m->markers._length == 4;
  const int los_only = m->markers._length == 1 && seen[1] == 1;
  CHECK(full || los_only, "markers: an array of %u markers (ids 0..3 seen %d %d %d %d, others %d): neither all four nor only id 1",
        m->markers._length, seen[0], seen[1], seen[2], seen[3], other);
  if (full) {
    ++marker_full;
    if (marker_full_first_wall < 0) marker_full_first_wall = now_s();
    const double st = stamp_s(&m->markers._buffer[0].header.stamp);
    if (last_full_stamp >= 0 && st - last_full_stamp > max_full_gap) max_full_gap = st - last_full_stamp;
    last_full_stamp = st;
  }
  if (los_only) ++marker_los_only;
}

/* ---- readers ---- */
#define TAKE_LOOP(reader, type, handler)                                               \
  do {                                                                                 \
    void* samples[BATCH] = {NULL};                                                     \
    dds_sample_info_t infos[BATCH];                                                    \
    dds_return_t n_;                                                                   \
    do {                                                                               \
      n_ = dds_take((reader), samples, infos, BATCH, BATCH);                           \
      for (dds_return_t i_ = 0; i_ < n_; ++i_)                                         \
        if (infos[i_].valid_data) handler((const type*)samples[i_]);                   \
      if (n_ > 0) {                                                                    \
        got += n_;                                                                     \
        dds_return_loan((reader), samples, n_);                                        \
        memset(samples, 0, sizeof samples);                                            \
      }                                                                                \
    } while (n_ == BATCH);                                                             \
  } while (0)

static void handle_state(const sightline_VehicleState* s) {
  if (strcmp(s->vehicle_id, g_vehicle) == 0) add_native(s);
}

/* Remote writers seen on DCPSPublication. */
typedef struct {
  dds_guid_t key;
  char topic[256], type[256];
  dds_reliability_kind_t reliability;
  dds_durability_kind_t durability;
} Publication;
#define MAX_PUBS 256
static Publication pubs[MAX_PUBS];
static int n_pubs = 0;

static void handle_publication(const dds_builtintopic_endpoint_t* e) {
  for (int i = 0; i < n_pubs; ++i)
    if (memcmp(&pubs[i].key, &e->key, sizeof e->key) == 0) return;
  if (n_pubs >= MAX_PUBS) return;
  Publication* p = &pubs[n_pubs++];
  p->key = e->key;
  snprintf(p->topic, sizeof p->topic, "%s", e->topic_name ? e->topic_name : "");
  snprintf(p->type, sizeof p->type, "%s", e->type_name ? e->type_name : "");
  dds_duration_t blocking;
  if (!e->qos || !dds_qget_reliability(e->qos, &p->reliability, &blocking)) p->reliability = DDS_RELIABILITY_BEST_EFFORT;
  if (!e->qos || !dds_qget_durability(e->qos, &p->durability)) p->durability = DDS_DURABILITY_VOLATILE;
}

/* rt/tf_static: one transform world -> ID/target, at the target, no rotation. The translation is
 * compared with task.target at the end (the main reader may hear it before the first state). */
typedef struct {
  long count;      /* messages */
  int ok;          /* one had the frames and the rotation */
  double tr[3];    /* its translation */
  double wait;     /* late joiner: seconds from its creation to it */
} StaticSeen;
static StaticSeen static_main, static_late;
static double late_created_at = 0;

static void check_tf_static(const TFMessage* m, const char* who, StaticSeen* seen) {
  ++seen->count;
  CHECK(m->transforms._length == 1, "%s tf_static: %u transforms, not 1", who, m->transforms._length);
  for (uint32_t i = 0; i < m->transforms._length; ++i) {
    const TransformStamped* t = &m->transforms._buffer[i];
    CHECK(t->header.stamp.nanosec < 1000000000u, "%s tf_static: nanosec %u", who, t->header.stamp.nanosec);
    if (strcmp(t->header.frame_id, "world") != 0 || strcmp(t->child_frame_id, g_target_frame) != 0) {
      CHECK(0, "%s tf_static: transform '%s' -> '%s', not 'world' -> '%s'", who, t->header.frame_id, t->child_frame_id,
            g_target_frame);
      continue;
    }
    const geometry_msgs_msg_dds__Quaternion_* q = &t->transform.rotation;
    const int rot = q->x == 0 && q->y == 0 && q->z == 0 && q->w == 1;
    CHECK(rot, "%s tf_static: rotation (%g, %g, %g, %g), not identity", who, q->x, q->y, q->z, q->w);
    if (rot && !seen->ok) {
      seen->ok = 1;
      seen->tr[0] = t->transform.translation.x;
      seen->tr[1] = t->transform.translation.y;
      seen->tr[2] = t->transform.translation.z;
      seen->wait = now_s() - late_created_at;
    }
  }
}
static void handle_tf_static(const TFMessage* m) { check_tf_static(m, "main", &static_main); }
static void handle_late_tf_static(const TFMessage* m) { check_tf_static(m, "late joiner", &static_late); }

enum { R_STATE, R_ODOM, R_TF, R_TF_STATIC, R_WRENCH, R_TASK, R_CLOCK, R_MARKERS, R_COUNT };
typedef struct {
  const char* topic_name;
  const dds_topic_descriptor_t* desc;
  const char* type_name;
  int depth;
  int transient_local;
} Endpoint;

static dds_entity_t make_reader(dds_entity_t participant, const Endpoint* ep) {
  const dds_entity_t topic = dds_create_topic(participant, ep->desc, ep->topic_name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "interop_ros2: dds_create_topic %s: %s\n", ep->topic_name, dds_strretcode(-topic));
    return topic;
  }
  char type[256] = "";
  const dds_return_t rc = dds_get_type_name(topic, type, sizeof type);
  CHECK(rc >= 0 && strcmp(type, ep->type_name) == 0, "topic %s: our type name '%s', not '%s'",
        ep->topic_name, type, ep->type_name);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, ep->depth);
  if (ep->transient_local) dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL); /* else VOLATILE */
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (reader < 0) fprintf(stderr, "interop_ros2: dds_create_reader %s: %s\n", ep->topic_name, dds_strretcode(-reader));
  return reader;
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int main(int argc, char** argv) {
  if (argc != 6) {
    fprintf(stderr, "usage: interop_ros2 DOMAIN NS ID HZ SECONDS\n");
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const char* ns = argv[2];
  g_vehicle = argv[3];
  const double hz = atof(argv[4]);
  const double seconds = atof(argv[5]);
  if (!(hz > 0) || !(seconds > 0) || strlen(ns) > 200 || strlen(g_vehicle) > 255) {
    fprintf(stderr, "interop_ros2: bad arguments\n");
    return 2;
  }
  const double marker_hz = hz < 10 ? hz : 10;
  snprintf(g_base_link, sizeof g_base_link, "%s/base_link", g_vehicle);
  snprintf(g_target_frame, sizeof g_target_frame, "%s/target", g_vehicle);
  char odom_name[512], wrench_name[512], task_name[512], markers_name[512];
  snprintf(odom_name, sizeof odom_name, "rt/%s/%s/odom", ns, g_vehicle);
  snprintf(wrench_name, sizeof wrench_name, "rt/%s/%s/wrench", ns, g_vehicle);
  snprintf(task_name, sizeof task_name, "rt/%s/%s/task", ns, g_vehicle);
  snprintf(markers_name, sizeof markers_name, "rt/%s/%s/markers", ns, g_vehicle);
  const Endpoint eps[R_COUNT] = {
      [R_STATE] = {"sightline/state", &sightline_VehicleState_desc, "sightline::VehicleState", 1000, 0},
      [R_ODOM] = {odom_name, &nav_msgs_msg_dds__Odometry__desc, "nav_msgs::msg::dds_::Odometry_", 10, 0},
      [R_TF] = {"rt/tf", &tf2_msgs_msg_dds__TFMessage__desc, "tf2_msgs::msg::dds_::TFMessage_", 100, 0},
      [R_TF_STATIC] = {"rt/tf_static", &tf2_msgs_msg_dds__TFMessage__desc, "tf2_msgs::msg::dds_::TFMessage_", 10, 1},
      [R_WRENCH] = {wrench_name, &geometry_msgs_msg_dds__WrenchStamped__desc, "geometry_msgs::msg::dds_::WrenchStamped_",
                    10, 0},
      [R_TASK] = {task_name, &std_msgs_msg_dds__Float64MultiArray__desc, "std_msgs::msg::dds_::Float64MultiArray_", 10, 0},
      [R_CLOCK] = {"rt/clock", &rosgraph_msgs_msg_dds__Clock__desc, "rosgraph_msgs::msg::dds_::Clock_", 10, 0},
      [R_MARKERS] = {markers_name, &visualization_msgs_msg_dds__MarkerArray__desc,
                     "visualization_msgs::msg::dds_::MarkerArray_", 10, 0},
  };

  pending = calloc(PENDING_MAX, sizeof *pending);
  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0 || !pending) {
    fprintf(stderr, "interop_ros2: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t pub_reader = dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  dds_entity_t readers[R_COUNT];
  int setup_ok = pub_reader >= 0;
  for (int i = 0; i < R_COUNT; ++i) {
    readers[i] = make_reader(participant, &eps[i]);
    setup_ok = setup_ok && readers[i] >= 0;
  }
  int rc = 0;
  dds_entity_t late_participant = 0, late_reader = 0;
  if (!setup_ok) {
    fprintf(stderr, "interop_ros2: cannot create the readers\n");
    rc = 2;
    goto out;
  }

  /* Poll everything: returns the number of samples taken. */
#define POLL_ALL()                                                                    \
  do {                                                                                \
    got = 0;                                                                          \
    TAKE_LOOP(readers[R_STATE], sightline_VehicleState, handle_state);                \
    TAKE_LOOP(readers[R_ODOM], Odometry, handle_odom);                                \
    TAKE_LOOP(readers[R_TF], TFMessage, handle_tf);                                   \
    TAKE_LOOP(readers[R_TF_STATIC], TFMessage, handle_tf_static);                     \
    TAKE_LOOP(readers[R_WRENCH], WrenchStamped, handle_wrench);                       \
    TAKE_LOOP(readers[R_TASK], Float64MultiArray, handle_task);                       \
    TAKE_LOOP(readers[R_CLOCK], Clock, handle_clock);                                 \
    TAKE_LOOP(readers[R_MARKERS], MarkerArray, handle_markers);                       \
    TAKE_LOOP(pub_reader, dds_builtintopic_endpoint_t, handle_publication);           \
    if (late_reader > 0) TAKE_LOOP(late_reader, TFMessage, handle_late_tf_static);    \
    resolve_all(0);                                                                   \
  } while (0)
  int got = 0;

  /* 0. The streams start: the first state and the first odometry, within 20 s. */
  double deadline = now_s() + 20.0;
  while ((native_count == 0 || stats[T_ODOM].received == 0) && now_s() < deadline) {
    POLL_ALL();
    if (got == 0) sleep_ms(1);
  }
  if (native_count == 0 || stats[T_ODOM].received == 0) {
    fprintf(stderr, "interop_ros2: timeout: %ld states, %ld odometry messages after 20 s\n", native_count,
            stats[T_ODOM].received);
    for (int j = 0; j < n_pubs; ++j)
      fprintf(stderr, "interop_ros2: a writer on the domain: '%s' (%s)\n", pubs[j].topic, pubs[j].type);
    rc = 2;
    goto out;
  }
  printf("interop_ros2: streams started (t = %.3f)\n", nat_last_t);

  /* 1. SECONDS of reading; the late joiner at a third of it, given 5 s. */
  const double t0 = now_s(), late_at = t0 + seconds / 3.0, end = t0 + seconds;
  double late_deadline = 0;
  while (now_s() < end || (late_reader > 0 && !static_late.ok && now_s() < late_deadline)) {
    if (!late_participant && now_s() >= late_at) {
      late_participant = dds_create_participant(domain, NULL, NULL);
      if (late_participant < 0) {
        fprintf(stderr, "interop_ros2: late participant: %s\n", dds_strretcode(-late_participant));
        rc = 2;
        goto out;
      }
      late_reader = make_reader(late_participant, &eps[R_TF_STATIC]); /* TRANSIENT_LOCAL, reliable */
      if (late_reader < 0) {
        rc = 2;
        goto out;
      }
      late_created_at = now_s();
      late_deadline = late_created_at + 5.0;
      printf("interop_ros2: late joiner created %.1f s into the run\n", now_s() - t0);
    }
    POLL_ALL();
    if (got == 0) sleep_ms(1);
  }
  /* A last look: what is still in flight, then every waiting record. */
  sleep_ms(100);
  POLL_ALL();
  resolve_all(1);

  /* ---- the summary and the end-of-run checks ---- */
  printf("interop_ros2: %ld native states (t %.3f .. %.3f)\n", native_count, nat_first_t, nat_last_t);
  for (int k = 0; k < T_COUNT; ++k) {
    const TopicStats* s = &stats[k];
    printf("interop_ros2: %-7s received %6ld, matched %6ld, unmatched %ld, before/after the native stream %ld/%ld, "
           "max stamp error %.0f ns\n",
           topic_label[k], s->received, s->matched, s->unmatched, s->early, s->late, s->max_stamp_err_ns);
  }
  printf("interop_ros2: tf_static %ld (main), %ld (late joiner%s)\n", static_main.count, static_late.count,
         static_late.ok ? "" : ", no valid one");
  printf("interop_ros2: max |R^T v - twist|/|v| %.3g, max ||q|^2-1| %.3g, max |z-%.2f| %.3g, max colour error %.3g\n",
         max_twist_rel, max_q_norm_err, ORBIT_ALTITUDE, max_z_err, max_color_err);
  printf("interop_ros2: arc: max |z - altitude| %.3g, max radius spread %.3g, max radius error %.3g; "
         "%ld full arrays, %ld line-of-sight only, largest gap between full arrays %.3f s\n",
         max_arc_z_err, max_arc_spread, max_arc_radius_err, marker_full, marker_los_only, max_full_gap);
  printf("interop_ros2: clock: max |clock - t of its step| %.3g s; task: %ld of %ld arrays on a step with odometry\n",
         max_clock_err, task_on_odom_step, stats[T_TASK].matched);

  /* 1. delivery */
  const long need = (long)(seconds * hz / 2), need_markers = (long)(seconds * marker_hz / 2);
  for (int k = 0; k < T_COUNT; ++k) {
    const long want = k == T_MARKER ? need_markers : need;
    const long have = k == T_MARKER ? stats[k].received : stats[k].matched;
    CHECK(have >= want, "%s: %ld %s, fewer than %ld", topic_label[k], have,
          k == T_MARKER ? "arrays" : "messages matched with a native step", want);
    const long resolved = stats[k].matched + stats[k].unmatched;
    CHECK(stats[k].unmatched <= UNMATCHED_MAX_FRACTION * (double)resolved,
          "%s: %ld of %ld messages match no native step (%s)", topic_label[k],
          stats[k].unmatched, resolved,
          k == T_TASK ? "values that are no step's" : "a stamp that is not the sim time of a step");
  }
  CHECK(task_on_odom_step >= (1.0 - UNMATCHED_MAX_FRACTION) * (double)stats[T_TASK].matched,
        "task: only %ld of %ld arrays carry the values of a step with odometry", task_on_odom_step, stats[T_TASK].matched);
  CHECK(static_main.ok, "rt/tf_static: no world -> %s transform delivered to the main (TRANSIENT_LOCAL) reader (%ld messages)",
        g_target_frame, static_main.count);
  if (static_main.ok)
    CHECK(eq3(static_main.tr, nat_last.target), "main tf_static: translation (%.17g, %.17g, %.17g) != task.target (%.17g, %.17g, %.17g)",
          static_main.tr[0], static_main.tr[1], static_main.tr[2], nat_last.target[0], nat_last.target[1], nat_last.target[2]);
  /* DCPSPublication: every expected remote writer, with its type and QoS. */
  for (int i = 0; i < R_COUNT; ++i) {
    int found = 0;
    for (int j = 0; j < n_pubs; ++j) {
      if (strcmp(pubs[j].topic, eps[i].topic_name) != 0) continue;
      ++found;
      CHECK(strcmp(pubs[j].type, eps[i].type_name) == 0, "DCPSPublication: topic '%s' has type '%s', not '%s'",
            pubs[j].topic, pubs[j].type, eps[i].type_name);
      CHECK(pubs[j].reliability == DDS_RELIABILITY_RELIABLE, "DCPSPublication: the writer of '%s' is not RELIABLE",
            pubs[j].topic);
      if (i != R_STATE) {
        const dds_durability_kind_t want = eps[i].transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE;
        CHECK(pubs[j].durability == want, "DCPSPublication: the writer of '%s' has durability %d, not %s", pubs[j].topic,
              (int)pubs[j].durability, eps[i].transient_local ? "TRANSIENT_LOCAL" : "VOLATILE");
      }
    }
    CHECK(found >= 1, "DCPSPublication: no writer of '%s'", eps[i].topic_name);
  }
  for (int j = 0; j < n_pubs; ++j) {
    int expected = 0;
    for (int i = 0; i < R_COUNT; ++i) expected = expected || strcmp(pubs[j].topic, eps[i].topic_name) == 0;
    if (!expected) printf("interop_ros2: note: another writer: '%s' (%s)\n", pubs[j].topic, pubs[j].type);
  }

  /* 5. decimation of the odometry stamps */
  if (n_odom_stamps >= 3) {
    const long nd = n_odom_stamps - 1;
    double* d = malloc((size_t)nd * sizeof *d);
    long off_grid = 0;
    for (long i = 0; i < nd; ++i) {
      d[i] = odom_stamps[i + 1] - odom_stamps[i];
      const long long k = llround(d[i] * hz);
      if (k < 1 || fabs(d[i] - (double)k / hz) > 1e-3 + 1e-9) {
        if (off_grid < 5)
          fprintf(stderr, "interop_ros2: odom stamps %.9f -> %.9f: %.9f s apart, not a multiple of 1/%g\n", odom_stamps[i],
                  odom_stamps[i + 1], d[i], hz);
        ++off_grid;
      }
    }
    qsort(d, (size_t)nd, sizeof *d, cmp_double);
    const double median = d[nd / 2];
    printf("interop_ros2: odom stamp steps: median %.6f s (1/HZ = %.6f), min %.6f, max %.6f, %ld off the 1/HZ grid\n",
           median, 1.0 / hz, d[0], d[nd - 1], off_grid);
    CHECK(off_grid == 0, "odom: %ld stamp differences not a multiple of 1/HZ (within one step)", off_grid);
    CHECK(fabs(median - 1.0 / hz) <= 1e-3, "odom: median stamp difference %.6f s, not 1/HZ = %.6f s", median, 1.0 / hz);
    free(d);
  } else {
    CHECK(0, "odom: %ld stamps, too few for the rate", n_odom_stamps);
  }

  /* 6. the late joiner */
  CHECK(static_late.ok && static_late.wait <= 5.0,
        "late joiner: no rt/tf_static world -> %s within 5 s (%ld messages)", g_target_frame, static_late.count);
  if (static_late.ok) {
    printf("interop_ros2: late joiner got rt/tf_static after %.3f s\n", static_late.wait);
    CHECK(eq3(static_late.tr, nat_last.target),
          "late joiner tf_static: translation (%.17g, %.17g, %.17g) != task.target (%.17g, %.17g, %.17g)", static_late.tr[0],
          static_late.tr[1], static_late.tr[2], nat_last.target[0], nat_last.target[1], nat_last.target[2]);
  }

  /* 7. markers: all four ids within 3 s, and again about every second; at most 10 Hz */
  CHECK(marker_full >= 1 && marker_full_first_wall - marker_first_wall <= 3.0,
        "markers: all four ids not seen within 3 s of the first array (%ld full arrays)", marker_full);
  CHECK(marker_full < 2 || max_full_gap <= 3.0, "markers: %.3f s (sim time) between two full arrays", max_full_gap);
  if (los_count >= 2)
    CHECK((double)(los_count - 1) <= (los_last_stamp - los_first_stamp) * marker_hz + 2.0,
          "markers: %ld line-of-sight markers over %.3f s: more than %g Hz", los_count, los_last_stamp - los_first_stamp,
          marker_hz);

  if (failures > 60) fprintf(stderr, "interop_ros2: (%d failed checks, the first 60 shown)\n", failures);
  printf("interop_ros2: %d failed checks\n", failures);
  if (failures) rc = 1;
out:
  if (late_participant > 0) dds_delete(late_participant);
  dds_delete(participant);
  for (int i = 0; i < n_pending; ++i) free(pending[i].pts);
  free(pending);
  free(odom_stamps);
  printf("interop_ros2: %s\n", rc == 0 ? "PASS" : "FAIL");
  return rc;
}
