/* The batched lanes of the vector env in C: one learner against one native opponent per lane.
 *
 * A second home of the tick, kept for speed: robozoo.arena.engine (the rules, in Python, compiled
 * by Cython into the native core) is the reference, and tests/test_native_lanes.py plays the same
 * battles through both and compares every observation, reward and score to the bit. Everything
 * here mirrors a function there, in the same order, under the same name; read that file first.
 *
 * Scope: two robots a lane, robot 0 the learner (an AdvancedRobot steered by its Box commands,
 * re-issued every tick of a step), robot 1 a shipped sample bot played natively:
 *   - Walls (robozoo.bots.standard.walls), a basic Robot, through a small model of the bot API's
 *     blocking calls and event dispatch (robozoo.bots.api: _Peer.process_events, Robot.ahead, ...);
 *   - SpinBot, Crazy, Target and VelociRobot (AdvancedRobots), MyFirstRobot, RamFire, TrackFire, Fire,
 *     Tracker and Corners (basic Robots), through the same model, statement by statement as its
 *     Python source reads;
 *   - SittingDuck, which sends nothing.
 * Every double is computed as Python computes it: the same libm calls, no FMA contraction
 * (setup.py's CFLAGS), Python's min/max/% on floats, CPython's math.hypot (vector_norm) and
 * random.Random (MT19937, getrandbits, random()).
 */
#ifndef ROBOZOO_NATIVE_LANES_H
#define ROBOZOO_NATIVE_LANES_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ rules (robozoo.arena.rules) */
#define ACCELERATION 1.0
#define DECELERATION 2.0
#define MAX_VELOCITY 8.0
#define RADAR_SCAN_RADIUS 1200.0
#define MIN_BULLET_POWER 0.1
#define MAX_BULLET_POWER 3.0
#define MAX_TURN_RATE 10.0
#define GUN_TURN_RATE 20.0
#define RADAR_TURN_RATE 45.0
#define ROBOT_HIT_DAMAGE 0.6
#define ROBOT_HIT_BONUS 1.2
#define ROBOT_SIZE 36.0
#define HALF_ROBOT 18.0
#define BULLET_RADIUS 3.0
#define START_ENERGY 100.0
#define START_GUN_HEAT 3.0
#define INACTIVITY_ZAP 0.1
#define INACTIVITY_ENERGY_STEP 10.0
#define DISABLED_ENERGY 0.01
#define WIN_HALT_TICKS 120
#define ROUND_END_TICKS 150
#define EVENT_MAX_AGE 2
#define SURVIVAL_SCORE 50.0
#define LAST_SURVIVOR_BONUS_PER_ROBOT 10.0
#define BULLET_KILL_BONUS_FRACTION 0.20
#define RAM_KILL_BONUS_FRACTION 0.30
#define MAX_AMOUNT 1e12
#define TIME_SCALE 1000.0
#define AGE_SCALE 20.0

#define NL_ROBOTS 2
#define NL_QUEUE 64
#define NL_FRAMES 8

static const double NL_PI = M_PI;
#define NL_TWO_PI (2.0 * M_PI)
#define NL_HALF_PI (M_PI / 2.0)
#define NL_RAD (M_PI / 180.0)

static inline double radians(double deg) { return deg * (M_PI / 180.0); }   /* CPython's math.radians */
static inline double single(double x) { float f = (float)x; return (double)f; }
/* Python's min(a, b) and max(a, b) of floats: the first unless the second is strictly beyond it */
static inline double pmin(double a, double b) { return b < a ? b : a; }
static inline double pmax(double a, double b) { return b > a ? b : a; }
/* Python's float % */
static inline double pmod(double v, double w) {
    double m = fmod(v, w);
    if (m != 0.0) { if ((w < 0) != (m < 0)) m += w; }
    else m = copysign(0.0, w);
    return m;
}

/* CPython 3.11's math.hypot of two numbers (Modules/mathmodule.c, vector_norm) */
typedef struct { double hi, lo; } DoubleLength;
static inline DoubleLength dl_fast_sum(double a, double b) {
    DoubleLength r; double x = a + b; double z = x - a; double y = (a - (x - z)) + (b - z);
    r.hi = x; r.lo = y; return r;
}
static inline DoubleLength dl_mul(double x, double y) {
    DoubleLength r; r.hi = x * y; r.lo = fma(x, y, -r.hi); return r;
}
static double vector_norm2(double a, double b, double max) {
    double vec[2] = {a, b};
    double x, h, scale, csum = 1.0, frac1 = 0.0, frac2 = 0.0;
    DoubleLength pr, sm; int max_e, i;
    if (isinf(max)) return max;
    if (max == 0.0) return max;
    frexp(max, &max_e);
    if (max_e < -1023) {
        for (i = 0; i < 2; i++) vec[i] /= DBL_MIN;
        return DBL_MIN * vector_norm2(vec[0], vec[1], max / DBL_MIN);
    }
    scale = ldexp(1.0, -max_e);
    for (i = 0; i < 2; i++) {
        x = vec[i] * scale;
        pr = dl_mul(x, x);
        sm = dl_fast_sum(csum, pr.hi);
        csum = sm.hi; frac1 += pr.lo; frac2 += sm.lo;
    }
    h = sqrt(csum - 1.0 + (frac1 + frac2));
    pr = dl_mul(-h, h);
    sm = dl_fast_sum(csum, pr.hi);
    csum = sm.hi; frac1 += pr.lo; frac2 += sm.lo;
    x = csum - 1.0 + (frac1 + frac2);
    h += x / (2.0 * h);
    return h / scale;
}
static double py_hypot(double x, double y) {
    double a = fabs(x), b = fabs(y), max = 0.0;
    if (isnan(x) || isnan(y)) { if (isinf(a) || isinf(b)) return INFINITY; return NAN; }
    if (a > max) max = a;
    if (b > max) max = b;
    return vector_norm2(a, b, max);
}

static inline double normalize(double angle) {          /* rules.normalize: [-180, 180) */
    double a = fmod(angle, 360.0);
    if (a >= 0.0) return a < 180.0 ? a : a - 360.0;
    return a >= -180.0 ? a : a + 360.0;
}
static inline double normalize_absolute(double angle) { double a = fmod(angle, 360.0); return a >= 0.0 ? a : a + 360.0; }
static inline double body_turn_rate(double v) { return (0.4 + 0.6 * (1.0 - fabs(v) / MAX_VELOCITY)) * radians(MAX_TURN_RATE); }
static inline double wall_hit_damage(double v) { return pmax(fabs(v) / 2.0 - 1.0, 0.0); }
static inline double clamp_power(double p) { return pmin(pmax(p, MIN_BULLET_POWER), MAX_BULLET_POWER); }
static inline double bullet_damage(double p) { double d = 4.0 * p; if (p > 1.0) d += 2.0 * (p - 1.0); return d; }
static inline double bullet_hit_bonus(double p) { return 3.0 * p; }
static inline double bullet_speed(double p) { return 20.0 - 3.0 * clamp_power(p); }
static inline double gun_heat_of(double p) { return 1.0 + p / 5.0; }
static double max_stopping_speed(double distance) {
    double root = sqrt(4.0 * distance + 1.0), t, s;
    if (root == INFINITY) return MAX_VELOCITY;
    t = ceil((root - 1.0) / 2.0);
    if (!(t > 1.0)) t = 1.0;            /* max(1, ceil(...)) */
    s = t * (t - 1.0);
    return 2.0 * (t - 1.0) + (distance - s) / t;
}
static double max_decel(double speed) {
    double decel_time = speed / DECELERATION, accel_time = 1.0 - decel_time;
    return pmin(1.0, decel_time) * DECELERATION + pmax(0.0, accel_time) * ACCELERATION;
}
static double new_velocity(double velocity, double distance, double max_velocity) {
    double goal;
    if (distance < 0.0) return -new_velocity(-velocity, -distance, max_velocity);
    if (distance == INFINITY) goal = max_velocity;
    else goal = pmin(max_stopping_speed(distance), max_velocity);
    if (velocity >= 0.0) return pmax(velocity - DECELERATION, pmin(goal, velocity + ACCELERATION));
    return pmax(velocity - ACCELERATION, pmin(goal, velocity + max_decel(-velocity)));
}

/* ------------------------------------------------------------------ geometry (robozoo.arena.geometry) */
static inline int boxes_overlap(double x1, double y1, double x2, double y2) {
    return fabs(x1 - x2) < ROBOT_SIZE && fabs(y1 - y2) < ROBOT_SIZE;
}
static inline int clip_side(double p, double q, double *t0, double *t1) {
    double t;
    if (p == 0.0) return !(q < 0.0);
    t = q / p;
    if (p < 0.0) { if (t > *t1) return 0; if (t > *t0) *t0 = t; return 1; }
    if (t < *t0) return 0;
    if (t < *t1) *t1 = t;
    return 1;
}
static int box_intersects_segment(double cx, double cy, double x1, double y1, double x2, double y2) {
    double xmin, xmax, ymin, ymax, dx, dy, t0 = 0.0, t1 = 1.0; int ok;
    if (!isfinite(x1 + y1 + x2 + y2 + cx + cy)) return 0;
    xmin = cx - HALF_ROBOT; xmax = cx + HALF_ROBOT; ymin = cy - HALF_ROBOT; ymax = cy + HALF_ROBOT;
    if (pmax(x1, x2) < xmin || pmin(x1, x2) > xmax || pmax(y1, y2) < ymin || pmin(y1, y2) > ymax) return 0;
    dx = x2 - x1; dy = y2 - y1;
    ok = clip_side(-dx, x1 - xmin, &t0, &t1);
    if (ok) ok = clip_side(dx, xmax - x1, &t0, &t1);
    if (ok) ok = clip_side(-dy, y1 - ymin, &t0, &t1);
    if (ok) ok = clip_side(dy, ymax - y1, &t0, &t1);
    return ok;
}
static int segments_intersect(double ax, double ay, double bx, double by, double cx, double cy, double dx, double dy) {
    double denom = (dy - cy) * (bx - ax) - (dx - cx) * (by - ay), ua, ub;
    if (denom == 0.0) return 0;
    ua = ((dx - cx) * (ay - cy) - (dy - cy) * (ax - cx)) / denom;
    if (ua < 0.0 || ua > 1.0) return 0;
    ub = ((bx - ax) * (ay - cy) - (by - ay) * (ax - cx)) / denom;
    return 0.0 <= ub && ub <= 1.0;
}
static inline double heading_to(double x, double y, double px, double py) { return atan2(px - x, py - y) * (180.0 / M_PI); }
static inline int within_sweep(double heading, double start, double extent) {
    double rel = normalize(heading - start);
    if (extent >= 0.0) return -1e-12 <= rel && rel <= extent + 1e-12;
    return extent - 1e-12 <= rel && rel <= 1e-12;
}
static inline int corner_in_sweep(double x, double y, double r2, double px, double py, double start, double extent) {
    return pow(px - x, 2.0) + pow(py - y, 2.0) <= r2 && within_sweep(heading_to(x, y, px, py), start, extent);
}
static int arc_crosses_edge(double x, double y, double r, double ax, double ay, double bx, double by, double start, double extent) {
    double dx = bx - ax, dy = by - ay, fx = ax - x, fy = ay - y;
    double a = dx * dx + dy * dy, b = 2 * (fx * dx + fy * dy), c = fx * fx + fy * fy - r * r;
    double disc = b * b - 4 * a * c, s, t;
    if (a == 0.0 || disc < 0.0) return 0;
    s = sqrt(disc);
    t = (-b - s) / (2 * a);
    if (0.0 <= t && t <= 1.0 && within_sweep(heading_to(x, y, ax + t * dx, ay + t * dy), start, extent)) return 1;
    t = (-b + s) / (2 * a);
    return 0.0 <= t && t <= 1.0 && within_sweep(heading_to(x, y, ax + t * dx, ay + t * dy), start, extent);
}
static int sector_intersects_box(double x, double y, double radius, double start, double extent, double cx, double cy) {
    double hs = radians(start), he, r2, left, right, bottom, top;
    if (box_intersects_segment(cx, cy, x, y, x + radius * sin(hs), y + radius * cos(hs))) return 1;
    if (extent == 0.0) return 0;
    he = radians(start + extent);
    if (box_intersects_segment(cx, cy, x, y, x + radius * sin(he), y + radius * cos(he))) return 1;
    r2 = radius * radius;
    left = cx - HALF_ROBOT; right = cx + HALF_ROBOT; bottom = cy - HALF_ROBOT; top = cy + HALF_ROBOT;
    if (corner_in_sweep(x, y, r2, left, bottom, start, extent) || corner_in_sweep(x, y, r2, right, bottom, start, extent)
        || corner_in_sweep(x, y, r2, right, top, start, extent) || corner_in_sweep(x, y, r2, left, top, start, extent)) return 1;
    return arc_crosses_edge(x, y, radius, left, bottom, right, bottom, start, extent)
        || arc_crosses_edge(x, y, radius, right, bottom, right, top, start, extent)
        || arc_crosses_edge(x, y, radius, right, top, left, top, start, extent)
        || arc_crosses_edge(x, y, radius, left, top, left, bottom, start, extent);
}

/* ------------------------------------------------------------------ Python's random.Random (MT19937) */
typedef struct { uint32_t mt[624]; int index; } MT;
static uint32_t mt_next(MT *r) {
    static const uint32_t mag01[2] = {0x0u, 0x9908b0dfu};
    uint32_t y; int kk;
    if (r->index >= 624) {
        for (kk = 0; kk < 624 - 397; kk++) {
            y = (r->mt[kk] & 0x80000000u) | (r->mt[kk + 1] & 0x7fffffffu);
            r->mt[kk] = r->mt[kk + 397] ^ (y >> 1) ^ mag01[y & 0x1u];
        }
        for (; kk < 623; kk++) {
            y = (r->mt[kk] & 0x80000000u) | (r->mt[kk + 1] & 0x7fffffffu);
            r->mt[kk] = r->mt[kk + (397 - 624)] ^ (y >> 1) ^ mag01[y & 0x1u];
        }
        y = (r->mt[623] & 0x80000000u) | (r->mt[0] & 0x7fffffffu);
        r->mt[623] = r->mt[396] ^ (y >> 1) ^ mag01[y & 0x1u];
        r->index = 0;
    }
    y = r->mt[r->index++];
    y ^= (y >> 11); y ^= (y << 7) & 0x9d2c5680u; y ^= (y << 15) & 0xefc60000u; y ^= (y >> 18);
    return y;
}
/* random.Random(seed) for a seed of at most 64 bits (_randommodule.c: init_by_array over its 32-bit words) */
static void mt_seed(MT *r, uint64_t seed) {
    uint32_t key[2] = {(uint32_t)seed, (uint32_t)(seed >> 32)}, *mt = r->mt;
    int len = key[1] ? 2 : 1, i = 1, j = 0, k;
    mt[0] = 19650218u;
    for (k = 1; k < 624; k++) mt[k] = 1812433253u * (mt[k - 1] ^ (mt[k - 1] >> 30)) + (uint32_t)k;
    for (k = 624 > len ? 624 : len; k; k--) {
        mt[i] = (mt[i] ^ ((mt[i - 1] ^ (mt[i - 1] >> 30)) * 1664525u)) + key[j] + (uint32_t)j;
        i++; j++;
        if (i >= 624) { mt[0] = mt[623]; i = 1; }
        if (j >= len) j = 0;
    }
    for (k = 623; k; k--) {
        mt[i] = (mt[i] ^ ((mt[i - 1] ^ (mt[i - 1] >> 30)) * 1566083941u)) - (uint32_t)i;
        i++;
        if (i >= 624) { mt[0] = mt[623]; i = 1; }
    }
    mt[0] = 0x80000000u;
    r->index = 624;
}
static inline double mt_random(MT *r) {
    uint32_t a = mt_next(r) >> 5, b = mt_next(r) >> 6;
    return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0);
}
static inline uint32_t mt_bits(MT *r, int k) { return mt_next(r) >> (32 - k); }
static inline int bit_length(unsigned n) { int k = 0; while (n) { k++; n >>= 1; } return k; }
static void shuffle_ints(MT *r, int *items, int len) {   /* engine._shuffle */
    int i, n, k, tmp; uint32_t j;
    for (i = len - 1; i > 0; i--) {
        n = i + 1; k = bit_length((unsigned)n);
        j = mt_bits(r, k);
        while (j >= (uint32_t)n) j = mt_bits(r, k);
        tmp = items[i]; items[i] = items[j]; items[j] = tmp;
    }
}

/* ------------------------------------------------------------------ events (robozoo.arena.events) */
enum { EV_SCANNED, EV_HIT_BY_BULLET, EV_HIT_WALL, EV_HIT_ROBOT, EV_BULLET_HIT, EV_BULLET_HIT_BULLET,
       EV_BULLET_MISSED, EV_ROBOT_DEATH, EV_WIN, EV_DEATH, EV_CUSTOM, EV_KINDS };
/* EV_CUSTOM: a bot's own Condition come true (robozoo.bots.api.CustomEvent, priority 80) */
static const int EV_PRIORITY[EV_KINDS] = {10, 20, 30, 40, 50, 55, 60, 70, 100, -1, 80};
static const int EV_CRITICAL[EV_KINDS] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0};
typedef struct {
    int kind, time, other, fault;        /* fault: HitRobotEvent.is_my_fault */
    double bearing, distance, energy, heading, velocity;
} Event;
#define NL_EVENTS 64
typedef struct { Event e[NL_EVENTS]; int n, overflow; } Events;
static inline Event *push_event(Events *es, int kind, int time) {
    Event *e;
    if (es->n >= NL_EVENTS) { es->overflow = 1; return &es->e[NL_EVENTS - 1]; }
    e = &es->e[es->n++];
    memset(e, 0, sizeof *e); e->kind = kind; e->time = time;
    return e;
}

/* ------------------------------------------------------------------ the engine (robozoo.arena.engine) */
typedef struct {
    double survival, last_survivor_bonus, bullet_damage, bullet_kill_bonus, ram_damage, ram_kill_bonus;
    long firsts, seconds, thirds;
} Score;
static inline double score_total(const Score *s) {
    return s->survival + s->last_survivor_bonus + s->bullet_damage + s->bullet_kill_bonus + s->ram_damage + s->ram_kill_bonus;
}

typedef struct {      /* an Intent, as the engine reads it */
    double distance, body_turn, gun_turn, radar_turn, fire_power, max_velocity, max_turn_rate;
    int adjust_gun, adjust_radar_body, adjust_radar_gun, scan, has_assist;
    double fire_assist_heading;
} Intent;
static inline void intent_defaults(Intent *c) {
    memset(c, 0, sizeof *c); c->max_velocity = MAX_VELOCITY; c->max_turn_rate = MAX_TURN_RATE;
}

typedef struct {
    int advanced;
    double x, y, heading, gun_heading, radar_heading, velocity, energy, gun_heat, distance, body_turn, gun_turn, radar_turn;
    double max_velocity, max_turn_rate;
    int adjust_gun, adjust_radar_body, adjust_radar_gun, scan, has_assist;
    double fire_power, fire_assist_heading;
    int alive, in_collision, overdriving, halted, turned_radar_with_gun, place;
    double last_heading, last_gun_heading, last_radar_heading, box_x, box_y;
    double heading_rad, gun_heading_rad, radar_heading_rad, body_turn_rad, gun_turn_rad, radar_turn_rad, max_turn_rate_rad;
    double last_heading_rad, last_gun_heading_rad, last_radar_heading_rad;
    Events events;
    Score score;
    double damage_to[NL_ROBOTS];
    int n_scanned; double scanned_headings[NL_ROBOTS];
} Body;

typedef struct {
    int owner, active;
    double power, heading, heading_rad, x, y, last_x, last_y, dx, dy;
} Bullet;

typedef struct {
    double width, height, cooling_rate; long inactivity_time; int rounds;
    MT rng;
    Body bodies[NL_ROBOTS]; int n;
    Bullet *bullets; int n_bullets, cap_bullets;
    int time, round_num, round_over, end_timer, inactive_turns, has_final;
    double inactivity_energy;
    Score final_scores[NL_ROBOTS];
} Arena;

static inline double box_of(double c) { return single(c - HALF_ROBOT) + HALF_ROBOT; }
static inline double deg(double rad) { return 180.0 * rad / NL_PI; }
static inline double deg_abs(double rad) {
    double d = 180.0 * rad / NL_PI;
    while (d < 0.0) d += 360.0;
    while (d >= 360.0) d -= 360.0;
    return d;
}
static inline double abs_angle(double a) { a = fmod(a, NL_TWO_PI); return a >= 0.0 ? a : a + NL_TWO_PI; }
static inline double rel_angle(double a) {
    a = fmod(a, NL_TWO_PI);
    if (a >= 0.0) return a < NL_PI ? a : a - NL_TWO_PI;
    return a >= -NL_PI ? a : a + NL_TWO_PI;
}
static double near_abs_angle(double a) {
    a = abs_angle(a);
    if (fabs(a - NL_PI) < 1e-5) return NL_PI;
    if (a < NL_PI) {
        if (fabs(a) < 1e-5) return 0.0;
        if (fabs(a - NL_HALF_PI) < 1e-5) return NL_HALF_PI;
    } else {
        if (fabs(a - 3.0 * NL_HALF_PI) < 1e-5) return 3.0 * NL_HALF_PI;
        if (fabs(a - NL_TWO_PI) < 1e-5) return 0.0;
    }
    return a;
}

static void body_reset(Body *b, double x, double y, double heading) {
    int adv = b->advanced;
    memset(b, 0, sizeof *b);
    b->advanced = adv;
    b->x = x; b->y = y; b->box_x = box_of(x); b->box_y = box_of(y);
    b->heading_rad = b->gun_heading_rad = b->radar_heading_rad = radians(heading);
    b->last_heading_rad = b->last_gun_heading_rad = b->last_radar_heading_rad = b->heading_rad;
    b->heading = b->gun_heading = b->radar_heading = deg_abs(b->heading_rad);
    b->last_heading = b->last_gun_heading = b->last_radar_heading = b->heading;
    b->max_turn_rate_rad = radians(MAX_TURN_RATE);
    b->energy = START_ENERGY; b->gun_heat = START_GUN_HEAT;
    b->max_velocity = MAX_VELOCITY; b->max_turn_rate = MAX_TURN_RATE;
    b->alive = 1;
}

static void arena_start_round(Arena *a) {
    int i, j, k, ok; double x = 0.0, y = 0.0, heading, px[NL_ROBOTS], py[NL_ROBOTS];
    a->round_num += 1; a->time = 0; a->n_bullets = 0; a->round_over = 0; a->end_timer = 0;
    a->has_final = 0; a->inactive_turns = 0;
    for (i = 0; i < a->n; i++) {
        for (k = 0; k < 1000; k++) {
            x = ROBOT_SIZE + mt_random(&a->rng) * (a->width - 2 * ROBOT_SIZE);
            y = ROBOT_SIZE + mt_random(&a->rng) * (a->height - 2 * ROBOT_SIZE);
            ok = 1;
            for (j = 0; j < i; j++) if (boxes_overlap(x, y, px[j], py[j])) { ok = 0; break; }
            if (ok) break;
        }
        heading = deg(NL_TWO_PI * mt_random(&a->rng));
        px[i] = x; py[i] = y;
        body_reset(&a->bodies[i], x, y, heading);
    }
}

static void disable(Body *b) {
    b->distance = b->body_turn = b->gun_turn = b->radar_turn = 0.0;
    b->body_turn_rad = b->gun_turn_rad = b->radar_turn_rad = 0.0;
}
static inline double number(double v, double dflt, double low, double high, int allow_inf) {   /* values.number */
    if (v != v) return dflt;
    if (v == INFINITY || v == -INFINITY) return allow_inf ? v : dflt;
    if (v < low) return low;
    if (v > high) return high;
    return v;
}

static void set_energy(Arena *a, Body *b, double energy, int counts_as_activity) {
    if (counts_as_activity && energy < b->energy) {
        a->inactivity_energy += b->energy - energy;
        while (a->inactivity_energy >= INACTIVITY_ENERGY_STEP) {
            a->inactivity_energy -= INACTIVITY_ENERGY_STEP;
            a->inactive_turns = 0;
        }
    }
    b->energy = energy;
    if (energy < DISABLED_ENERGY) { b->energy = 0.0; disable(b); }
}
static void kill(Arena *a, Body *b) {
    a->inactive_turns = 0;
    if (b->alive) { b->alive = 0; b->velocity = 0.0; push_event(&b->events, EV_DEATH, a->time); }
}

static void load(Body *b, const Intent *c) {
    double turn, rate;
    b->distance = number(c->distance, 0.0, -MAX_AMOUNT, MAX_AMOUNT, 1);
    turn = number(c->body_turn, 0.0, -MAX_AMOUNT, MAX_AMOUNT, 0);
    if (turn != b->body_turn) { b->body_turn = turn; b->body_turn_rad = radians(turn); }
    turn = number(c->gun_turn, 0.0, -MAX_AMOUNT, MAX_AMOUNT, 0);
    if (turn != b->gun_turn) { b->gun_turn = turn; b->gun_turn_rad = radians(turn); }
    turn = number(c->radar_turn, 0.0, -MAX_AMOUNT, MAX_AMOUNT, 0);
    if (turn != b->radar_turn) { b->radar_turn = turn; b->radar_turn_rad = radians(turn); }
    b->max_velocity = fabs(number(c->max_velocity, MAX_VELOCITY, -MAX_VELOCITY, MAX_VELOCITY, 0));
    rate = fabs(number(c->max_turn_rate, MAX_TURN_RATE, -MAX_TURN_RATE, MAX_TURN_RATE, 0));
    if (rate != b->max_turn_rate) { b->max_turn_rate = rate; b->max_turn_rate_rad = pmin(radians(rate), radians(MAX_TURN_RATE)); }
    b->adjust_gun = c->adjust_gun; b->adjust_radar_body = c->adjust_radar_body; b->adjust_radar_gun = c->adjust_radar_gun;
    b->scan = c->scan;
    b->fire_power = number(c->fire_power, 0.0, 0.0, MAX_BULLET_POWER, 0);
    b->has_assist = c->has_assist && isfinite(c->fire_assist_heading);
    b->fire_assist_heading = c->fire_assist_heading;
    if (b->energy == 0.0) disable(b);
}

static int fire(Arena *a, int i) {
    Body *b = &a->bodies[i]; Bullet *bl; double requested = b->fire_power, power, heading, speed; int k, seen = 0;
    b->fire_power = 0.0;
    if (b->gun_heat > 0.0 || b->energy <= 0.0) return 0;
    power = pmin(b->energy, clamp_power(requested));
    heading = b->gun_heading_rad;
    if (b->has_assist && !b->advanced && b->turned_radar_with_gun) {
        for (k = 0; k < b->n_scanned; k++) if (b->scanned_headings[k] == b->fire_assist_heading) seen = 1;
        if (seen) heading = abs_angle(radians(b->fire_assist_heading));
    }
    set_energy(a, b, b->energy - power, 1);
    b->gun_heat += gun_heat_of(power);
    if (a->n_bullets >= a->cap_bullets) {
        int cap = a->cap_bullets ? 2 * a->cap_bullets : 16;
        Bullet *grown = (Bullet *)realloc(a->bullets, cap * sizeof(Bullet));
        if (!grown) return -1;
        a->bullets = grown; a->cap_bullets = cap;
    }
    bl = &a->bullets[a->n_bullets++];
    bl->owner = i; bl->power = power; bl->heading_rad = heading; bl->heading = deg(heading);
    bl->x = bl->last_x = b->x; bl->y = bl->last_y = b->y;
    speed = bullet_speed(power);
    bl->dx = speed * sin(heading); bl->dy = speed * cos(heading);
    bl->active = 1;
    return 0;
}

static void bullet_hit(Arena *a, Bullet *bl, int vi) {
    Body *owner = &a->bodies[bl->owner], *victim = &a->bodies[vi]; Event *e;
    double damage = bullet_damage(bl->power), dealt = pmin(damage, victim->energy);
    set_energy(a, victim, victim->energy - damage, 1);
    owner->score.bullet_damage += dealt;
    owner->damage_to[vi] = owner->damage_to[vi] + dealt;
    if (victim->energy <= 0.0 && victim->alive) {
        kill(a, victim);
        owner->score.bullet_kill_bonus += BULLET_KILL_BONUS_FRACTION * owner->damage_to[vi];
    }
    if (owner->alive) set_energy(a, owner, owner->energy + bullet_hit_bonus(bl->power), 1);
    bl->active = 0;
    e = push_event(&victim->events, EV_HIT_BY_BULLET, a->time);
    e->other = bl->owner; e->bearing = deg(rel_angle(bl->heading_rad + NL_PI - victim->heading_rad)); e->heading = bl->heading;
    e = push_event(&owner->events, EV_BULLET_HIT, a->time);
    e->other = vi; e->energy = victim->energy;
}

static void move_bullets(Arena *a) {
    int order[512], *idx = order, n = a->n_bullets, i, j, k, victim; Bullet *bl, *other; double r = BULLET_RADIUS;
    if (n > 512) { idx = (int *)malloc(n * sizeof(int)); if (!idx) return; }
    for (i = 0; i < n; i++) idx[i] = i;
    shuffle_ints(&a->rng, idx, n);
    for (i = 0; i < n; i++) {
        bl = &a->bullets[idx[i]];
        if (!bl->active) continue;
        bl->last_x = bl->x; bl->last_y = bl->y;
        bl->x += bl->dx; bl->y += bl->dy;
        if (bl->x - r <= 0 || bl->y - r <= 0 || bl->x + r >= a->width || bl->y + r >= a->height) {
            bl->active = 0;
            push_event(&a->bodies[bl->owner].events, EV_BULLET_MISSED, a->time);
            continue;
        }
        victim = -1;
        for (k = 0; k < a->n; k++) {
            Body *b = &a->bodies[k];
            if (k != bl->owner && b->alive && box_intersects_segment(b->box_x, b->box_y, bl->last_x, bl->last_y, bl->x, bl->y)) {
                victim = k; break;
            }
        }
        if (victim >= 0) { bullet_hit(a, bl, victim); continue; }
        for (j = 0; j < n; j++) {
            other = &a->bullets[idx[j]];
            if (other != bl && other->active && other->owner != bl->owner
                && segments_intersect(other->last_x, other->last_y, other->x, other->y, bl->last_x, bl->last_y, bl->x, bl->y)) {
                bl->active = other->active = 0;
                bl->x = bl->last_x; bl->y = bl->last_y; other->x = other->last_x; other->y = other->last_y;
                push_event(&a->bodies[bl->owner].events, EV_BULLET_HIT_BULLET, a->time);
                push_event(&a->bodies[other->owner].events, EV_BULLET_HIT_BULLET, a->time);
                break;
            }
        }
    }
    if (idx != order) free(idx);
    for (i = 0, k = 0; i < n; i++) if (a->bullets[i].active) a->bullets[k++] = a->bullets[i];
    a->n_bullets = k;
}

static inline double limited(double remaining, double rate) {
    if (remaining > 0.0) return remaining < rate ? remaining : rate;
    return remaining > -rate ? remaining : -rate;
}
static double stopping_distance(double velocity) {
    double speed = fabs(velocity), distance = 0.0;
    while (speed > 0.0) { speed = new_velocity(speed, 0.0, MAX_VELOCITY); distance += speed; }
    return distance;
}
static void turn_body(Body *b) {
    double remaining = b->body_turn_rad, rate, turn;
    if (remaining == 0.0) return;
    rate = pmin(b->max_turn_rate_rad, body_turn_rate(b->velocity));
    turn = limited(remaining, rate);
    b->body_turn_rad = turn == remaining ? 0.0 : remaining - turn;
    b->heading_rad += turn; b->gun_heading_rad += turn; b->radar_heading_rad += turn;
    if (b->adjust_gun) b->gun_turn_rad -= turn;
    if (b->adjust_radar_body) b->radar_turn_rad -= turn;
    b->heading_rad = b->body_turn_rad == 0.0 ? near_abs_angle(b->heading_rad) : abs_angle(b->heading_rad);
}
static void turn_gun(Body *b) {
    double remaining = b->gun_turn_rad, turn;
    if (remaining != 0.0) {
        turn = limited(remaining, radians(GUN_TURN_RATE));
        b->gun_turn_rad = turn == remaining ? 0.0 : remaining - turn;
        b->gun_heading_rad += turn; b->radar_heading_rad += turn;
        if (b->adjust_radar_gun) b->radar_turn_rad -= turn;
    }
    b->gun_heading_rad = abs_angle(b->gun_heading_rad);
}
static void turn_radar(Body *b) {
    double remaining = b->radar_turn_rad, turn;
    if (remaining != 0.0) {
        turn = limited(remaining, radians(RADAR_TURN_RATE));
        b->radar_turn_rad = turn == remaining ? 0.0 : remaining - turn;
        b->radar_heading_rad += turn;
    }
    b->radar_heading_rad = abs_angle(b->radar_heading_rad);
}
static void move(Body *b) {
    double distance = b->distance, v = new_velocity(b->velocity, distance, b->max_velocity), h;
    b->velocity = v;
    if (b->overdriving && fabs(v) < 1e-5) { distance = 0.0; b->overdriving = 0; }
    if (!(distance * v < 0.0)) b->overdriving = stopping_distance(v) > fabs(distance);
    b->distance = distance - v;
    if (v != 0.0) {
        h = b->heading_rad;
        b->x += v * sin(h); b->y += v * cos(h);
        b->box_x = box_of(b->x); b->box_y = box_of(b->y);
    }
}
static void check_walls(Arena *a, Body *b) {
    double width = a->width, height = a->height, half = HALF_ROBOT, fix_x = 0.0, fix_y = 0.0, bearing = 0.0, tan_h;
    int hit = 0; Event *e;
    if (b->x > width - half) { hit = 1; fix_x = width - half - b->x; bearing = rel_angle(NL_HALF_PI - b->heading_rad); }
    if (b->x < half) { hit = 1; fix_x = half - b->x; bearing = rel_angle(3.0 * NL_HALF_PI - b->heading_rad); }
    if (b->y > height - half) { hit = 1; fix_y = height - half - b->y; bearing = rel_angle(-b->heading_rad); }
    if (b->y < half) { hit = 1; fix_y = half - b->y; bearing = rel_angle(NL_PI - b->heading_rad); }
    if (!hit) return;
    e = push_event(&b->events, EV_HIT_WALL, a->time); e->bearing = deg(bearing);
    if (fmod(b->heading_rad, NL_HALF_PI) != 0.0) {
        tan_h = tan(b->heading_rad);
        if (fix_x == 0.0) fix_x = fix_y * tan_h;
        else if (fix_y == 0.0) fix_y = fix_x / tan_h;
        else if (fabs(fix_x / tan_h) > fabs(fix_y)) fix_y = fix_x / tan_h;
        else if (fabs(fix_y * tan_h) > fabs(fix_x)) fix_x = fix_y * tan_h;
    }
    b->x = pmin(pmax(b->x + fix_x, half), width - half);
    b->y = pmin(pmax(b->y + fix_y, half), height - half);
    b->box_x = box_of(b->x); b->box_y = box_of(b->y);
    if (b->advanced) set_energy(a, b, b->energy - wall_hit_damage(b->velocity), 0);
    b->distance = 0.0; b->velocity = 0.0;
}
static void check_rams(Arena *a, int bi) {
    Body *b = &a->bodies[bi], *other; int oi; double angle, bearing, v, h; Event *e;
    b->in_collision = 0;
    for (oi = 0; oi < a->n; oi++) {
        other = &a->bodies[oi];
        if (oi == bi || !other->alive || !boxes_overlap(b->box_x, b->box_y, other->box_x, other->box_y)) continue;
        angle = atan2(other->x - b->x, other->y - b->y);
        bearing = rel_angle(angle - b->heading_rad);
        v = b->velocity;
        if (!((v > 0.0 && -NL_HALF_PI < bearing && bearing < NL_HALF_PI) || (v < 0.0 && (bearing < -NL_HALF_PI || bearing > NL_HALF_PI))))
            continue;
        b->in_collision = 1;
        h = b->heading_rad;
        b->x -= v * sin(h); b->y -= v * cos(h);
        b->velocity = 0.0; b->distance = 0.0;
        b->score.ram_damage += ROBOT_HIT_BONUS;
        b->damage_to[oi] = b->damage_to[oi] + ROBOT_HIT_DAMAGE;
        set_energy(a, b, b->energy - ROBOT_HIT_DAMAGE, 1);
        set_energy(a, other, other->energy - ROBOT_HIT_DAMAGE, 1);
        if (other->energy == 0.0 && other->alive) {
            kill(a, other);
            b->score.ram_kill_bonus += RAM_KILL_BONUS_FRACTION * b->damage_to[oi];
        }
        e = push_event(&b->events, EV_HIT_ROBOT, a->time); e->other = oi; e->bearing = deg(bearing); e->energy = other->energy; e->fault = 1;
        e = push_event(&other->events, EV_HIT_ROBOT, a->time); e->other = bi;
        e->bearing = deg(rel_angle(NL_PI + angle - other->heading_rad)); e->energy = b->energy;
    }
}
static void zap(Arena *a, Body *b, double amount) {
    if (b->energy == 0.0) { kill(a, b); return; }
    b->energy -= amount;
    if (b->energy < INACTIVITY_ZAP) { b->energy = 0.0; disable(b); }
}
static void move_robot(Arena *a, int i, double zap_amount) {
    Body *b = &a->bodies[i]; double cooled = b->gun_heat - a->cooling_rate, last_x, last_y;
    b->gun_heat = cooled > 0.0 ? cooled : 0.0;
    b->last_heading = b->heading; b->last_gun_heading = b->gun_heading; b->last_radar_heading = b->radar_heading;
    b->last_heading_rad = b->heading_rad; b->last_gun_heading_rad = b->gun_heading_rad; b->last_radar_heading_rad = b->radar_heading_rad;
    last_x = b->x; last_y = b->y;
    if (!b->in_collision) turn_body(b);
    turn_gun(b); turn_radar(b); move(b); check_walls(a, b); check_rams(a, i);
    b->heading = deg_abs(b->heading_rad); b->gun_heading = deg_abs(b->gun_heading_rad); b->radar_heading = deg_abs(b->radar_heading_rad);
    b->body_turn = deg(b->body_turn_rad); b->gun_turn = deg(b->gun_turn_rad); b->radar_turn = deg(b->radar_turn_rad);
    if (!b->scan)
        b->scan = (b->last_heading_rad != b->heading_rad || b->last_gun_heading_rad != b->gun_heading_rad
                   || b->last_radar_heading_rad != b->radar_heading_rad || last_x != b->x || last_y != b->y);
    if (b->alive && zap_amount != 0.0) zap(a, b, zap_amount);
}
static void scan(Arena *a, int bi) {
    Body *b = &a->bodies[bi], *other; int oi; double start, extent, dx, dy, bearing; Event *e;
    b->scan = 0;
    b->turned_radar_with_gun = b->last_gun_heading_rad == b->last_radar_heading_rad && b->gun_heading_rad == b->radar_heading_rad;
    start = deg(b->last_radar_heading_rad);
    extent = deg(rel_angle(b->radar_heading_rad - b->last_radar_heading_rad));
    b->n_scanned = 0;
    for (oi = 0; oi < a->n; oi++) {
        other = &a->bodies[oi];
        if (oi == bi || !other->alive) continue;
        if (!sector_intersects_box(b->x, b->y, RADAR_SCAN_RADIUS, start, extent, other->box_x, other->box_y)) continue;
        dx = other->x - b->x; dy = other->y - b->y;
        bearing = deg(rel_angle(atan2(dx, dy) - b->heading_rad));
        e = push_event(&b->events, EV_SCANNED, a->time);
        e->other = oi; e->bearing = bearing; e->distance = py_hypot(dx, dy); e->energy = other->energy;
        e->heading = deg(other->heading_rad); e->velocity = other->velocity;
        if (!b->advanced) b->scanned_headings[b->n_scanned++] = normalize_absolute(b->heading + bearing);
    }
}
static void handle_deaths(Arena *a) {
    int i, j, alive = 0, any = 0;
    for (i = 0; i < a->n; i++) { if (!a->bodies[i].alive && a->bodies[i].place == 0) any = 1; if (a->bodies[i].alive) alive++; }
    if (!any) return;
    for (i = 0; i < a->n; i++) {
        Body *d = &a->bodies[i];
        if (d->alive || d->place != 0) continue;
        for (j = 0; j < a->n; j++) if (a->bodies[j].alive) a->bodies[j].score.survival += SURVIVAL_SCORE;
        d->place = alive + 1;
        if (d->place == 1) d->score.firsts += 1;
        else if (d->place == 2) d->score.seconds += 1;
        else if (d->place == 3) d->score.thirds += 1;
        for (j = 0; j < a->n; j++) if (a->bodies[j].alive) { Event *e = push_event(&a->bodies[j].events, EV_ROBOT_DEATH, a->time); e->other = i; }
    }
}
static void shutdown_turn(Arena *a) {
    int i;
    if (a->end_timer == 0) {
        for (i = 0; i < a->n; i++) {
            Body *b = &a->bodies[i];
            if (!b->alive) continue;
            b->score.last_survivor_bonus += LAST_SURVIVOR_BONUS_PER_ROBOT * (a->n - 1);
            b->score.firsts += 1; b->place = 1;
            push_event(&b->events, EV_WIN, a->time);
        }
        for (i = 0; i < a->n; i++) a->final_scores[i] = a->bodies[i].score;
        a->has_final = 1;
    }
    if (a->end_timer == WIN_HALT_TICKS + 2) for (i = 0; i < a->n; i++) a->bodies[i].halted = 1;
    a->end_timer += 1;
    if (a->end_timer > ROUND_END_TICKS) a->round_over = 1;
}
/* Arena.tick: intents[i] NULL keeps robot i's last commands */
static int arena_tick(Arena *a, Intent *const *intents) {
    int order[NL_ROBOTS], i, alive = 0; double zap_amount;
    a->time += 1;
    for (i = 0; i < a->n; i++) { a->bodies[i].events.n = 0; order[i] = i; }
    shuffle_ints(&a->rng, order, a->n);
    for (i = 0; i < a->n; i++) {                                   /* 1. load commands, create shots */
        Body *b = &a->bodies[order[i]];
        if (b->alive && !b->halted) {
            if (intents[order[i]] != NULL) load(b, intents[order[i]]);
            if (b->fire_power > 0.0 && fire(a, order[i]) < 0) return -1;
        }
    }
    if (a->n_bullets) move_bullets(a);                              /* 2. bullets */
    zap_amount = a->inactive_turns > a->inactivity_time ? INACTIVITY_ZAP : 0.0;
    shuffle_ints(&a->rng, order, a->n);
    for (i = 0; i < a->n; i++) if (a->bodies[order[i]].alive) move_robot(a, order[i], zap_amount);   /* 3. robots */
    shuffle_ints(&a->rng, order, a->n);
    for (i = 0; i < a->n; i++) {                                   /* 4. radar */
        Body *b = &a->bodies[order[i]];
        if (b->alive) { b->turned_radar_with_gun = 0; if (b->scan) scan(a, order[i]); }
    }
    handle_deaths(a);                                               /* 5. deaths, places, survival */
    for (i = 0; i < a->n; i++) alive += a->bodies[i].alive;
    if (alive <= 1) shutdown_turn(a);                               /* 6. round end bookkeeping */
    a->inactive_turns += 1;                                         /* 7. */
    for (i = 0; i < a->n; i++) if (a->bodies[i].events.overflow) return -2;
    return 0;
}

/* ------------------------------------------------------------------ the bot API, for the native sample bots (robozoo.bots.api) */
enum { BOT_SITTINGDUCK, BOT_WALLS, BOT_SPINBOT, BOT_MYFIRSTROBOT, BOT_RAMFIRE, BOT_TRACKFIRE, BOT_FIRE, BOT_CRAZY,
       BOT_TARGET, BOT_TRACKER, BOT_CORNERS, BOT_VELOCIROBOT, BOT_KINDS };
static const int BOT_ADVANCED[BOT_KINDS] = {1, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1};         /* AdvancedRobot or a basic Robot */
static const int BOT_PROGRAM[BOT_KINDS] = {0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};          /* a program to run (SittingDuck's run() returns at once) */
enum { FR_RUN, FR_SCANNED, FR_HIT_ROBOT, FR_HIT_BY_BULLET, FR_WIN, FR_HIT_WALL, FR_CUSTOM };   /* run() or an on_* */
/* the blocking calls (CALL_WAIT_TURN: wait_for(turn_remaining == 0); CALL_IDLE: run() has returned, the robot idles) */
enum { CALL_NONE, CALL_AHEAD, CALL_TURN, CALL_GUN, CALL_FIRE, CALL_SCAN, CALL_WAIT_TURN, CALL_IDLE, CALL_STOP, CALL_RESUME,
       CALL_TICK };      /* CALL_TICK: execute(), one tick */
enum { ST_STATEMENT, ST_RESUMED, ST_DISPATCH, ST_AFTER_TICK };
#define NO_PRIORITY (-1000000000)

typedef struct {
    int kind, pc, call, state;
    int saved_top_priority, saved_top_event;     /* what the handler's dispatch restores */
    int has_event; Event event;                  /* the event it handles */
    int scan_was;                                /* scan() inside on_scanned_robot: the flag before it */
    double value;                                /* a local of the handler (TrackFire's bearing from the gun) */
} Frame;

typedef struct {
    int kind, alive_program;
    /* the status the robot last got (RobotStatus) */
    double st_heading, st_gun_heading, st_radar_heading, st_energy, st_gun_heat; int st_time;
    Intent cmd;
    Event queue[NL_QUEUE]; int nq;
    int top_priority, top_event_valid; Event top_event;
    int interruptible_scanned;                   /* ScannedRobotEvent's priority in peer.interruptible (it outlives rounds) */
    int rescan_was;                              /* -1: None */
    Frame frames[NL_FRAMES]; int depth;
    int peek; double move_amount;                /* Walls's own fields */
    int turn_direction;                          /* RamFire's */
    int dist;                                    /* Fire's sidestep */
    int moving_forward;                          /* Crazy's */
    int has_condition; double trigger;           /* Target's custom event and its energy trigger */
    int count, tracking; double gun_turn_amt;    /* Tracker's */
    int opponents, stop_when_see_robot, gun_increment, loop_i;   /* Corners's ... */
    int battle_corner;                           /* ... and its corner, kept for the battle (self.battle.corner) */
    int stopped_valid; double stopped[4], last_saved[4];   /* stop()'s saved movement; last_saved outlives a round */
    int st_others;
    int turn_counter; double velocity_rate, turn_rate, gun_rotation_rate, radar_rotation_rate;   /* VelociRobot's */
    int overflow;
} Bot;

static void bot_status(Bot *bot, const Arena *a, const Body *b) {
    bot->st_heading = b->heading; bot->st_gun_heading = b->gun_heading; bot->st_radar_heading = b->radar_heading;
    bot->st_energy = b->energy; bot->st_gun_heat = b->gun_heat; bot->st_time = a->time;
    bot->st_others = 0;
    for (int i = 0; i < a->n; i++) if (a->bodies[i].alive && &a->bodies[i] != b) bot->st_others++;
}
/* _Peer.update: the new status, the remaining amounts, and the tick's events */
static void bot_update(Bot *bot, const Arena *a, const Body *b, const Events *evs) {
    int k;
    bot_status(bot, a, b);
    bot->cmd.distance = b->distance; bot->cmd.body_turn = b->body_turn; bot->cmd.gun_turn = b->gun_turn; bot->cmd.radar_turn = b->radar_turn;
    bot->cmd.fire_power = 0.0; bot->cmd.has_assist = 0; bot->cmd.scan = 0;
    if (!BOT_PROGRAM[bot->kind]) return;         /* SittingDuck has no handlers: its queue changes nothing */
    for (k = 0; k < evs->n; k++) {
        if (bot->nq >= NL_QUEUE) { bot->overflow = 1; break; }
        bot->queue[bot->nq++] = evs->e[k];
    }
}
static inline int ev_before(const Event *x, const Event *y) {     /* _event_order: (time, -priority) */
    if (x->time != y->time) return x->time < y->time;
    return EV_PRIORITY[x->kind] > EV_PRIORITY[y->kind];
}
static void sort_queue(Bot *bot) {                                 /* a stable insertion sort, as list.sort */
    int i, j; Event tmp;
    for (i = 1; i < bot->nq; i++) {
        tmp = bot->queue[i];
        for (j = i - 1; j >= 0 && ev_before(&tmp, &bot->queue[j]); j--) bot->queue[j + 1] = bot->queue[j];
        bot->queue[j + 1] = tmp;
    }
}
static void purge_queue(Bot *bot) {                                /* EventQueue.clear(now - 2) */
    int i, k = 0, now = bot->st_time;
    for (i = 0; i < bot->nq; i++)
        if (EV_CRITICAL[bot->queue[i].kind] || bot->queue[i].time > now - EVENT_MAX_AGE) bot->queue[k++] = bot->queue[i];
    bot->nq = k;
}
static int handler_of(int bot_kind, int ev_kind) {      /* the bot's on_* for this event, -1: none */
    switch (bot_kind) {
    case BOT_WALLS: case BOT_SPINBOT: case BOT_RAMFIRE:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_ROBOT ? FR_HIT_ROBOT : -1;
    case BOT_MYFIRSTROBOT:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_BY_BULLET ? FR_HIT_BY_BULLET : -1;
    case BOT_TRACKFIRE:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_WIN ? FR_WIN : -1;
    case BOT_FIRE:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_BY_BULLET ? FR_HIT_BY_BULLET
             : ev_kind == EV_HIT_ROBOT ? FR_HIT_ROBOT : -1;
    case BOT_CRAZY:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_WALL ? FR_HIT_WALL
             : ev_kind == EV_HIT_ROBOT ? FR_HIT_ROBOT : -1;
    case BOT_TARGET:
        return ev_kind == EV_CUSTOM ? FR_CUSTOM : -1;
    case BOT_TRACKER:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_ROBOT ? FR_HIT_ROBOT : ev_kind == EV_WIN ? FR_WIN : -1;
    case BOT_CORNERS:
        return ev_kind == EV_SCANNED ? FR_SCANNED : -1;
    case BOT_VELOCIROBOT:
        return ev_kind == EV_SCANNED ? FR_SCANNED : ev_kind == EV_HIT_BY_BULLET ? FR_HIT_BY_BULLET
             : ev_kind == EV_HIT_WALL ? FR_HIT_WALL : -1;
    }
    return -1;
}
static void set_fire(Bot *bot, double power) {                     /* Robot.set_fire */
    if (!isfinite(power) || bot->st_gun_heat > 0.0 || bot->st_energy <= 0.0) return;
    bot->cmd.fire_power = power;
    if (!BOT_ADVANCED[bot->kind] && bot->top_event_valid && bot->top_event.kind == EV_SCANNED && bot->top_event.time == bot->st_time
        && bot->st_gun_heading == bot->st_radar_heading) {
        bot->cmd.has_assist = 1;
        bot->cmd.fire_assist_heading = normalize_absolute(bot->st_heading + bot->top_event.bearing);
    }
}
/* start a blocking call in frame f: set its command, then tick */
static void start_call(Bot *bot, Frame *f, int call, double amount) {
    f->call = call;
    switch (call) {
    case CALL_AHEAD: bot->cmd.distance = amount; break;
    case CALL_TURN: bot->cmd.body_turn = amount; break;
    case CALL_GUN: bot->cmd.gun_turn = amount; break;
    case CALL_FIRE: set_fire(bot, amount); break;
    case CALL_STOP:                                   /* Robot.set_stop */
        if (!bot->stopped_valid) {
            bot->stopped_valid = 1;
            bot->stopped[0] = bot->last_saved[0] = bot->cmd.distance; bot->stopped[1] = bot->last_saved[1] = bot->cmd.body_turn;
            bot->stopped[2] = bot->last_saved[2] = bot->cmd.gun_turn; bot->stopped[3] = bot->last_saved[3] = bot->cmd.radar_turn;
        }
        bot->cmd.distance = bot->cmd.body_turn = bot->cmd.gun_turn = bot->cmd.radar_turn = 0.0;
        break;
    case CALL_RESUME:                                 /* Robot.set_resume */
        if (bot->stopped_valid) {
            bot->cmd.distance = bot->stopped[0]; bot->cmd.body_turn = bot->stopped[1];
            bot->cmd.gun_turn = bot->stopped[2]; bot->cmd.radar_turn = bot->stopped[3];
            bot->stopped_valid = 0;
        }
        break;
    case CALL_SCAN:
        bot->cmd.scan = 1;
        if (bot->top_priority != EV_PRIORITY[EV_SCANNED]) { f->scan_was = -1; break; }
        f->scan_was = bot->interruptible_scanned;
        bot->interruptible_scanned = 1;
        bot->rescan_was = f->scan_was;
        break;
    }
    f->state = ST_RESUMED;        /* the tick's yield: the engine runs, then the robot resumes here */
}
/* a blocking call after its tick: 1 when it is done, 0 when it ticks again */
static int call_done(Bot *bot, Frame *f) {
    switch (f->call) {
    case CALL_AHEAD: return bot->cmd.distance == 0.0;
    case CALL_TURN: return bot->cmd.body_turn == 0.0;
    case CALL_GUN: return bot->cmd.gun_turn == 0.0;
    case CALL_WAIT_TURN: return bot->cmd.body_turn == 0.0;
    case CALL_IDLE: return 0;
    case CALL_SCAN:
        if (f->scan_was >= 0) { bot->rescan_was = -1; if (!f->scan_was) bot->interruptible_scanned = 0; }
        return 1;
    default: return 1;
    }
}
/* the handler bodies, statement by statement: 1 when a blocking call started (the robot yields), 0 when the handler returned */
static int walls_statement(Bot *bot, Frame *f, double width, double height) {
    switch (f->kind) {
    case FR_RUN:
        switch (f->pc) {
        case 0: bot->move_amount = pmax(width, height); bot->peek = 0; f->pc = 1;
                start_call(bot, f, CALL_TURN, -pmod(bot->st_heading, 90.0)); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_AHEAD, bot->move_amount); return 1;
        case 2: bot->peek = 1; f->pc = 3; start_call(bot, f, CALL_GUN, 90.0); return 1;
        case 3: f->pc = 4; start_call(bot, f, CALL_TURN, 90.0); return 1;
        case 4: bot->peek = 1; f->pc = 5; start_call(bot, f, CALL_AHEAD, bot->move_amount); return 1;
        case 5: bot->peek = 0; f->pc = 4; start_call(bot, f, CALL_TURN, 90.0); return 1;
        }
        return 0;
    case FR_SCANNED:
        switch (f->pc) {
        case 0: f->pc = 1; start_call(bot, f, CALL_FIRE, 2.0); return 1;
        case 1: f->pc = 2; if (bot->peek) { start_call(bot, f, CALL_SCAN, 0.0); return 1; } return 0;
        }
        return 0;
    case FR_HIT_ROBOT:
        if (f->pc == 0) {
            double bearing = f->event.bearing;
            f->pc = 1;
            start_call(bot, f, CALL_AHEAD, (-90 < bearing && bearing < 90) ? -100.0 : 100.0);
            return 1;
        }
        return 0;
    }
    return 0;
}
/* SpinBot (robozoo.bots.standard.spinbot), an AdvancedRobot */
static int spinbot_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:                                     /* while True: set_turn_right(10000); set_max_velocity(5); ahead(10000) */
        bot->cmd.body_turn = 10000.0;
        bot->cmd.max_velocity = pmin(fabs(5.0), MAX_VELOCITY);
        f->pc = 0;
        start_call(bot, f, CALL_AHEAD, 10000.0);
        return 1;
    case FR_SCANNED:                                 /* fire(3) */
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_FIRE, 3.0); return 1; }
        return 0;
    case FR_HIT_ROBOT:                               /* if -10 < bearing < 10: fire(3); if is_my_fault: turn_right(10) */
        if (f->pc == 0) {
            f->pc = 1;
            if (-10 < f->event.bearing && f->event.bearing < 10) { start_call(bot, f, CALL_FIRE, 3.0); return 1; }
        }
        if (f->pc == 1) {
            f->pc = 2;
            if (f->event.fault) { start_call(bot, f, CALL_TURN, 10.0); return 1; }
        }
        return 0;
    }
    return 0;
}
/* MyFirstRobot (robozoo.bots.standard.myfirstrobot), a basic Robot */
static int myfirstrobot_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:                                     /* while True: ahead(100); turn_gun_right(360); back(100); turn_gun_right(360) */
        switch (f->pc) {
        case 0: f->pc = 1; start_call(bot, f, CALL_AHEAD, 100.0); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_GUN, 360.0); return 1;
        case 2: f->pc = 3; start_call(bot, f, CALL_AHEAD, -100.0); return 1;
        case 3: f->pc = 0; start_call(bot, f, CALL_GUN, 360.0); return 1;
        }
        return 0;
    case FR_SCANNED:                                 /* fire(1) */
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_FIRE, 1.0); return 1; }
        return 0;
    case FR_HIT_BY_BULLET:                           /* turn_left(90 - bearing) */
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_TURN, -(90 - f->event.bearing)); return 1; }
        return 0;
    }
    return 0;
}
/* RamFire (robozoo.bots.standard.ramfire), a basic Robot */
static int ramfire_statement(Bot *bot, Frame *f) {
    double energy;
    switch (f->kind) {
    case FR_RUN:                                     /* while True: turn_right(5 * turn_direction) */
        f->pc = 0; start_call(bot, f, CALL_TURN, 5.0 * bot->turn_direction); return 1;
    case FR_SCANNED:                                 /* turn toward it, ram it, scan */
        switch (f->pc) {
        case 0: bot->turn_direction = f->event.bearing >= 0 ? 1 : -1;
                f->pc = 1; start_call(bot, f, CALL_TURN, f->event.bearing); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_AHEAD, f->event.distance + 5); return 1;
        case 2: f->pc = 3; start_call(bot, f, CALL_SCAN, 0.0); return 1;
        }
        return 0;
    case FR_HIT_ROBOT:                               /* turn toward it, fire by its energy, push on */
        switch (f->pc) {
        case 0: bot->turn_direction = f->event.bearing >= 0 ? 1 : -1;
                f->pc = 1; start_call(bot, f, CALL_TURN, f->event.bearing); return 1;
        case 1: energy = f->event.energy; f->pc = 2;
                if (energy > 16) { start_call(bot, f, CALL_FIRE, 3.0); return 1; }
                if (energy > 10) { start_call(bot, f, CALL_FIRE, 2.0); return 1; }
                if (energy > 4) { start_call(bot, f, CALL_FIRE, 1.0); return 1; }
                if (energy > 2) { start_call(bot, f, CALL_FIRE, 0.5); return 1; }
                if (energy > 0.4) { start_call(bot, f, CALL_FIRE, 0.1); return 1; }
                /* fall through: no shot */
        case 2: f->pc = 3; start_call(bot, f, CALL_AHEAD, 40.0); return 1;
        }
        return 0;
    }
    return 0;
}
/* TrackFire (robozoo.bots.standard.trackfire), a basic Robot */
static int trackfire_statement(Bot *bot, Frame *f) {
    double b;
    switch (f->kind) {
    case FR_RUN:                                     /* while True: turn_gun_right(10) */
        f->pc = 0; start_call(bot, f, CALL_GUN, 10.0); return 1;
    case FR_SCANNED:
        switch (f->pc) {
        case 0: b = f->value = normalize(bot->st_heading + f->event.bearing - bot->st_gun_heading);
                f->pc = fabs(b) <= 3 ? 1 : 2;
                start_call(bot, f, CALL_GUN, b); return 1;
        case 1: f->pc = 2;                           /* aimed: fire if the gun is cool */
                if (bot->st_gun_heat == 0) { start_call(bot, f, CALL_FIRE, pmin(3 - fabs(f->value), bot->st_energy - 0.1)); return 1; }
                /* fall through */
        case 2: f->pc = 3;
                if (f->value == 0) { start_call(bot, f, CALL_SCAN, 0.0); return 1; }
                return 0;
        }
        return 0;
    case FR_WIN:                                     /* a victory dance: turn_right(36000) */
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_TURN, 36000.0); return 1; }
        return 0;
    }
    return 0;
}
/* Fire (robozoo.bots.standard.fire), a basic Robot */
static int fire_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:                                     /* while True: turn_gun_right(5) */
        f->pc = 0; start_call(bot, f, CALL_GUN, 5.0); return 1;
    case FR_SCANNED:                                 /* fire(3) when close and strong, else fire(1); then scan() */
        switch (f->pc) {
        case 0: f->pc = 1;
                start_call(bot, f, CALL_FIRE, (f->event.distance < 50 && bot->st_energy > 50) ? 3.0 : 1.0); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_SCAN, 0.0); return 1;
        }
        return 0;
    case FR_HIT_BY_BULLET:                           /* turn across the bullet's line, step aside, scan */
        switch (f->pc) {
        case 0: f->pc = 1; start_call(bot, f, CALL_TURN, normalize(90 - (bot->st_heading - f->event.heading))); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_AHEAD, (double)bot->dist); return 1;
        case 2: bot->dist *= -1; f->pc = 3; start_call(bot, f, CALL_SCAN, 0.0); return 1;
        }
        return 0;
    case FR_HIT_ROBOT:                               /* gun onto the rammer, fire(3) */
        switch (f->pc) {
        case 0: f->pc = 1; start_call(bot, f, CALL_GUN, normalize(f->event.bearing + bot->st_heading - bot->st_gun_heading)); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_FIRE, 3.0); return 1;
        }
        return 0;
    }
    return 0;
}
/* Crazy (robozoo.bots.standard.crazy), an AdvancedRobot */
static void crazy_reverse_direction(Bot *bot) {
    if (bot->moving_forward) { bot->cmd.distance = -40000.0; bot->moving_forward = 0; }
    else { bot->cmd.distance = 40000.0; bot->moving_forward = 1; }
}
static int crazy_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:        /* while True: set_ahead(40000); set_turn_right(90), wait; set_turn_left(180), wait; set_turn_right(180), wait */
        switch (f->pc) {
        case 0: bot->cmd.distance = 40000.0; bot->moving_forward = 1; bot->cmd.body_turn = 90.0;
                f->pc = 1; start_call(bot, f, CALL_WAIT_TURN, 0.0); return 1;
        case 1: bot->cmd.body_turn = -180.0; f->pc = 2; start_call(bot, f, CALL_WAIT_TURN, 0.0); return 1;
        case 2: bot->cmd.body_turn = 180.0; f->pc = 0; start_call(bot, f, CALL_WAIT_TURN, 0.0); return 1;
        }
        return 0;
    case FR_HIT_WALL: crazy_reverse_direction(bot); return 0;
    case FR_SCANNED:
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_FIRE, 1.0); return 1; }
        return 0;
    case FR_HIT_ROBOT: if (f->event.fault) crazy_reverse_direction(bot); return 0;
    }
    return 0;
}
/* Target (robozoo.bots.standard.target), an AdvancedRobot: a custom event when its energy falls to the trigger */
static int target_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:                                     /* add_custom_event(energy <= trigger); run() returns */
        if (f->pc == 0) { bot->has_condition = 1; f->pc = 1; start_call(bot, f, CALL_IDLE, 0.0); return 1; }
        return 0;
    case FR_CUSTOM:                                  /* trigger -= 20; turn_left(65); ahead(100) */
        switch (f->pc) {
        case 0: bot->trigger -= 20; f->pc = 1; start_call(bot, f, CALL_TURN, -65.0); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_AHEAD, 100.0); return 1;
        }
        return 0;
    }
    return 0;
}
/* Tracker (robozoo.bots.standard.tracker), a basic Robot (in 1v1 the one rival is always the tracked one) */
static int tracker_statement(Bot *bot, Frame *f) {
    const Event *e = &f->event;
    switch (f->kind) {
    case FR_RUN:
        switch (f->pc) {
        case 0: bot->cmd.adjust_gun = 1;                  /* set_adjust_gun_for_robot_turn(True) */
                f->pc = 2; start_call(bot, f, CALL_GUN, bot->gun_turn_amt); return 1;
        case 2: bot->count += 1;                          /* the search sweep, wider after a while */
                if (bot->count > 2) bot->gun_turn_amt = -10.0;
                if (bot->count > 5) bot->gun_turn_amt = 10.0;
                if (bot->count > 11) bot->tracking = 0;
                f->pc = 2; start_call(bot, f, CALL_GUN, bot->gun_turn_amt); return 1;
        }
        return 0;
    case FR_SCANNED:
        switch (f->pc) {
        case 0: bot->tracking = 1; bot->count = 0;
                bot->gun_turn_amt = normalize(e->bearing + bot->st_heading - bot->st_radar_heading);
                f->pc = e->distance > 150 ? 1 : 10;
                start_call(bot, f, CALL_GUN, bot->gun_turn_amt); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_TURN, e->bearing); return 1;        /* far: drive up to it */
        case 2: f->pc = 3; start_call(bot, f, CALL_AHEAD, e->distance - 140); return 1;
        case 10: f->pc = 11; start_call(bot, f, CALL_FIRE, 3.0); return 1;             /* near: fire hard */
        case 11: f->pc = 12;
                 if (e->distance < 100) {
                     start_call(bot, f, CALL_AHEAD, (-90 < e->bearing && e->bearing <= 90) ? -40.0 : 40.0); return 1;
                 }
                 /* fall through */
        case 12: f->pc = 13; start_call(bot, f, CALL_SCAN, 0.0); return 1;
        }
        return 0;
    case FR_HIT_ROBOT:
        switch (f->pc) {
        case 0: bot->tracking = 1;
                bot->gun_turn_amt = normalize(e->bearing + bot->st_heading - bot->st_radar_heading);
                f->pc = 1; start_call(bot, f, CALL_GUN, bot->gun_turn_amt); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_FIRE, 3.0); return 1;
        case 2: f->pc = 3; start_call(bot, f, CALL_AHEAD, -50.0); return 1;
        }
        return 0;
    case FR_WIN:                                          /* 50 times: turn_right(30); turn_left(30) */
        switch (f->pc) {
        case 0: if (f->value >= 50) return 0;
                f->pc = 1; start_call(bot, f, CALL_TURN, 30.0); return 1;
        case 1: f->value += 1; f->pc = 0; start_call(bot, f, CALL_TURN, -30.0); return 1;
        }
        return 0;
    }
    return 0;
}
/* Corners (robozoo.bots.standard.corners), a basic Robot: its corner is kept for the battle */
static inline double corners_fire_power(const Bot *bot, double distance) {      /* smart_fire */
    if (distance > 200 || bot->st_energy < 15) return 1.0;
    if (distance > 50) return 2.0;
    return 3.0;
}
static int corners_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:
        switch (f->pc) {
        case 0: bot->opponents = bot->st_others;                                   /* go_corner() */
                bot->stop_when_see_robot = 0;
                f->pc = 1; start_call(bot, f, CALL_TURN, normalize(bot->battle_corner - bot->st_heading)); return 1;
        case 1: bot->stop_when_see_robot = 1; f->pc = 2; start_call(bot, f, CALL_AHEAD, 5000.0); return 1;
        case 2: f->pc = 3; start_call(bot, f, CALL_TURN, -90.0); return 1;
        case 3: f->pc = 4; start_call(bot, f, CALL_AHEAD, 5000.0); return 1;
        case 4: f->pc = 5; start_call(bot, f, CALL_GUN, -90.0); return 1;
        case 5: bot->gun_increment = 3; bot->loop_i = 0;                              /* the sweep: 30 steps each way */
                /* fall through */
        case 6: if (bot->loop_i >= 30) { bot->gun_increment *= -1; bot->loop_i = 0; }
                bot->loop_i += 1;
                f->pc = 6; start_call(bot, f, CALL_GUN, -(double)bot->gun_increment); return 1;
        }
        return 0;
    case FR_SCANNED:
        switch (f->pc) {
        case 0: if (!bot->stop_when_see_robot) { f->pc = 9; start_call(bot, f, CALL_FIRE, corners_fire_power(bot, f->event.distance)); return 1; }
                f->pc = 1; start_call(bot, f, CALL_STOP, 0.0); return 1;
        case 1: f->pc = 2; start_call(bot, f, CALL_FIRE, corners_fire_power(bot, f->event.distance)); return 1;
        case 2: f->pc = 3; start_call(bot, f, CALL_SCAN, 0.0); return 1;
        case 3: f->pc = 4; start_call(bot, f, CALL_RESUME, 0.0); return 1;
        }
        return 0;
    }
    return 0;
}
/* Corners.on_death: after a bad round, the next corner */
static void corners_died(Bot *bot) {
    int corner;
    if (bot->opponents == 0) return;
    if ((double)(bot->opponents - bot->st_others) / (double)bot->opponents < 0.75) {
        corner = bot->battle_corner + 90;
        bot->battle_corner = corner == 270 ? -90 : corner;
    }
}
/* VelociRobot (robozoo.bots.standard.velocirobot), a RateControlRobot (robozoo.bots.ratecontrol) */
static void ratecontrol_execute(Bot *bot) {           /* RateControlRobot.execute: the rates as commands */
    bot->cmd.max_velocity = pmin(fabs(bot->velocity_rate), MAX_VELOCITY);
    if (bot->velocity_rate > 0) bot->cmd.distance = INFINITY;
    else if (bot->velocity_rate < 0) bot->cmd.distance = -INFINITY;
    else bot->cmd.distance = 0.0;
    bot->cmd.gun_turn = bot->gun_rotation_rate;
    bot->cmd.radar_turn = bot->radar_rotation_rate;
    bot->cmd.body_turn = bot->turn_rate;
}
static int velocirobot_statement(Bot *bot, Frame *f) {
    switch (f->kind) {
    case FR_RUN:
        if (f->pc == 0) { bot->gun_rotation_rate = 15.0; f->pc = 1; }
        if (bot->turn_counter % 64 == 0) { bot->turn_rate = 0.0; bot->velocity_rate = 4.0; }   /* straight, forward at 4 */
        if (bot->turn_counter % 64 == 32) bot->velocity_rate = -6.0;                            /* backward at 6 */
        bot->turn_counter += 1;
        ratecontrol_execute(bot);
        start_call(bot, f, CALL_TICK, 0.0); return 1;
    case FR_SCANNED:
        if (f->pc == 0) { f->pc = 1; start_call(bot, f, CALL_FIRE, 1.0); return 1; }
        return 0;
    case FR_HIT_BY_BULLET: bot->turn_rate = 5.0; return 0;
    case FR_HIT_WALL: bot->velocity_rate = -bot->velocity_rate; return 0;
    }
    return 0;
}
static int bot_statement(Bot *bot, Frame *f, double width, double height) {
    switch (bot->kind) {
    case BOT_WALLS: return walls_statement(bot, f, width, height);
    case BOT_SPINBOT: return spinbot_statement(bot, f);
    case BOT_MYFIRSTROBOT: return myfirstrobot_statement(bot, f);
    case BOT_RAMFIRE: return ramfire_statement(bot, f);
    case BOT_TRACKFIRE: return trackfire_statement(bot, f);
    case BOT_FIRE: return fire_statement(bot, f);
    case BOT_CRAZY: return crazy_statement(bot, f);
    case BOT_TARGET: return target_statement(bot, f);
    case BOT_TRACKER: return tracker_statement(bot, f);
    case BOT_CORNERS: return corners_statement(bot, f);
    case BOT_VELOCIROBOT: return velocirobot_statement(bot, f);
    }
    return 0;
}
/* the handler on top of the stack returned (or was interrupted): back into its caller's dispatch */
static void pop_frame(Bot *bot, int interrupted) {
    Frame *f = &bot->frames[bot->depth - 1];
    if (!interrupted && f->has_event && EV_PRIORITY[f->event.kind] == EV_PRIORITY[EV_SCANNED]) bot->interruptible_scanned = 0;
    if (interrupted && f->call == CALL_SCAN && f->scan_was >= 0) bot->rescan_was = -1;   /* scan()'s finally */
    bot->top_priority = f->saved_top_priority;
    bot->top_event_valid = f->saved_top_event;
    if (f->saved_top_event && bot->depth >= 2) bot->top_event = bot->frames[bot->depth - 2].event;
    bot->depth -= 1;
    bot->frames[bot->depth - 1].state = ST_DISPATCH;
}
/* run the robot's program up to its next tick (the driver's next(program)): after update() */
static void bot_advance(Bot *bot, double width, double height) {
    int guard = 0;
    if (!BOT_PROGRAM[bot->kind] || !bot->alive_program) return;
    while (guard++ < 100000) {
        Frame *f = &bot->frames[bot->depth - 1];
        switch (f->state) {
        case ST_STATEMENT:
            if (bot_statement(bot, f, width, height)) return;           /* yielded: the tick's commands are bot->cmd */
            if (f->kind == FR_RUN) { bot->alive_program = 0; return; }  /* (the programs' run never returns) */
            pop_frame(bot, 0);
            break;
        case ST_RESUMED:                                                /* _tick after its yield */
            f->state = (bot->nq || bot->has_condition) ? ST_DISPATCH : ST_AFTER_TICK;
            if (f->state == ST_DISPATCH) {                              /* process_events' entry */
                purge_queue(bot);
                if (bot->has_condition && bot->st_energy <= bot->trigger) {   /* Target's Condition.test() */
                    Event *e;
                    if (bot->nq >= NL_QUEUE) { bot->overflow = 1; return; }
                    e = &bot->queue[bot->nq++];
                    memset(e, 0, sizeof *e); e->kind = EV_CUSTOM; e->time = bot->st_time;
                }
            }
            break;
        case ST_DISPATCH: {                                             /* process_events' loop */
            int p, h; Event e;
            if (!bot->nq) { f->state = ST_AFTER_TICK; break; }
            sort_queue(bot);
            e = bot->queue[0]; p = EV_PRIORITY[e.kind];
            if (p < bot->top_priority) { f->state = ST_AFTER_TICK; break; }
            if (p == bot->top_priority) {
                if (p == EV_PRIORITY[EV_SCANNED] && bot->interruptible_scanned) {
                    bot->interruptible_scanned = 0;                      /* EventInterrupted: the handler starts over */
                    pop_frame(bot, 1);
                } else f->state = ST_AFTER_TICK;
                break;
            }
            memmove(bot->queue, bot->queue + 1, (bot->nq - 1) * sizeof(Event)); bot->nq -= 1;
            h = handler_of(bot->kind, e.kind);
            if (h < 0) { if (p == EV_PRIORITY[EV_SCANNED]) bot->interruptible_scanned = 0; break; }
            if (bot->depth >= NL_FRAMES) { bot->overflow = 1; return; }
            {
                Frame *n = &bot->frames[bot->depth++];
                memset(n, 0, sizeof *n);
                n->kind = h; n->state = ST_STATEMENT; n->has_event = 1; n->event = e; n->scan_was = -1;
                n->saved_top_priority = bot->top_priority; n->saved_top_event = bot->top_event_valid;
                bot->top_priority = p; bot->top_event_valid = 1; bot->top_event = e;
            }
            break;
        }
        case ST_AFTER_TICK:
            if (call_done(bot, f)) { f->call = CALL_NONE; f->state = ST_STATEMENT; }
            else { f->state = ST_RESUMED; return; }                     /* another tick */
            break;
        }
    }
    bot->overflow = 1;
}
/* BotDriver.start_round: a fresh robot object and peer; run its code up to its first tick */
static void bot_start_round(Bot *bot, const Arena *a, const Body *b) {
    int keep = bot->interruptible_scanned, kind = bot->kind, corner = bot->battle_corner, k;
    double saved[4];
    for (k = 0; k < 4; k++) saved[k] = bot->last_saved[k];
    memset(bot, 0, sizeof *bot);
    bot->kind = kind; bot->interruptible_scanned = keep; bot->rescan_was = -1; bot->battle_corner = corner;
    /* Robocode starts every round stopped, with the movement the last stop() saved (issue 12) */
    for (k = 0; k < 4; k++) bot->last_saved[k] = bot->stopped[k] = saved[k];
    bot->stopped_valid = 1;
    intent_defaults(&bot->cmd);
    bot_status(bot, a, b);
    bot->top_priority = NO_PRIORITY;
    bot->turn_direction = 1; bot->dist = 50; bot->trigger = 80.0; bot->gun_turn_amt = 10.0;   /* the bots' __init__ */
    bot->alive_program = 1;
    bot->depth = 1;
    bot->frames[0].kind = FR_RUN; bot->frames[0].state = ST_STATEMENT; bot->frames[0].scan_was = -1;
    bot_advance(bot, a->width, a->height);
}
/* BotDriver.died: a robot that dies inside scan() from on_scanned_robot still restores the flag */
static void bot_died(Bot *bot) {
    if (bot->rescan_was == 0) bot->interruptible_scanned = 0;
    if (bot->kind == BOT_CORNERS) corners_died(bot);
    bot->alive_program = 0;
}

/* ------------------------------------------------------------------ the learner's knowledge (robozoo.arena.observation) */
typedef struct { int seen; double x, y, heading, velocity, energy; int time; } Knowledge;
static void knowledge_learn(Knowledge *k, const Body *b, const Events *evs) {
    int i; double an;
    for (i = 0; i < evs->n; i++) {
        const Event *e = &evs->e[i];
        if (e->kind == EV_SCANNED) {
            an = (b->heading + e->bearing) * NL_RAD;
            k->x = b->x + e->distance * sin(an); k->y = b->y + e->distance * cos(an);
            k->heading = e->heading; k->velocity = e->velocity; k->energy = e->energy; k->time = e->time;
            k->seen = 1;
        } else if (e->kind == EV_ROBOT_DEATH) {
            k->seen = 0;                 /* one rival: forgetting it leaves none */
        }
    }
}
static const float OBS_LOW[33] = {0,0,-1,-1,-1,-1,-1,-1,-1,0,0,-1,-1,-1,-1,0,0, 0,0,-1,-1,-1,-1,0,0,-1,-1,-1, 0,0,0,0,0};
static const float OBS_HIGH[33] = {1,1,1,1,1,1,1,1,1,2,1,1,1,1,1,1,1, 1,1,1,1,1,1,1,2,1,1,1, 1,1,1,1,1};
static void knowledge_values(const Knowledge *k, const Arena *a, const Body *b, double diagonal, int flags, float *out) {
    double v[33], hr = b->heading * NL_RAD, gr = b->gun_heading * NL_RAD, rr = b->radar_heading * NL_RAD;
    int others = 0, n_others = a->n - 1, i;
    for (i = 0; i < a->n; i++) if (a->bodies[i].alive && &a->bodies[i] != b) others++;
    v[0] = b->x / a->width; v[1] = b->y / a->height; v[2] = sin(hr); v[3] = cos(hr); v[4] = sin(gr); v[5] = cos(gr);
    v[6] = sin(rr); v[7] = cos(rr); v[8] = b->velocity / MAX_VELOCITY; v[9] = b->energy / 100.0; v[10] = b->gun_heat / START_GUN_HEAT;
    v[11] = tanh(b->distance / 100.0); v[12] = tanh(b->body_turn / 45.0); v[13] = tanh(b->gun_turn / 45.0);
    v[14] = tanh(b->radar_turn / 45.0); v[15] = (double)others / (double)n_others; v[16] = tanh(a->time / TIME_SCALE);
    if (k->seen) {
        double dx = k->x - b->x, dy = k->y - b->y, ab = atan2(dx, dy), rh = k->heading * NL_RAD;
        v[17] = 1.0; v[18] = tanh((double)(a->time - k->time) / AGE_SCALE); v[19] = sin(ab - gr); v[20] = cos(ab - gr);
        v[21] = sin(ab - hr); v[22] = cos(ab - hr); v[23] = py_hypot(dx, dy) / diagonal;
        v[24] = k->energy / 100.0; v[25] = sin(rh); v[26] = cos(rh); v[27] = k->velocity / MAX_VELOCITY;
    } else {
        static const double unseen[11] = {0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0};
        for (i = 0; i < 11; i++) v[17 + i] = unseen[i];
    }
    for (i = 0; i < 5; i++) v[28 + i] = (flags >> i) & 1 ? 1.0 : 0.0;
    for (i = 0; i < 33; i++) {                       /* store_rows: clipped, then rounded to float32 */
        double x = v[i], lo = OBS_LOW[i], hi = OBS_HIGH[i];
        if (x < lo) x = lo; else if (x > hi) x = hi;
        out[i] = (float)x;
    }
}
static inline int event_flags(const Events *evs) {       /* EVENT_FLAGS: bullet hit us, wall, ram, our hit, our miss */
    int i, f = 0;
    for (i = 0; i < evs->n; i++) switch (evs->e[i].kind) {
        case EV_HIT_BY_BULLET: f |= 1; break; case EV_HIT_WALL: f |= 2; break; case EV_HIT_ROBOT: f |= 4; break;
        case EV_BULLET_HIT: f |= 8; break; case EV_BULLET_MISSED: f |= 16; break; }
    return f;
}

/* ------------------------------------------------------------------ a lane (robozoo.arena.vector.Lane) */
typedef struct { Score scores[NL_ROBOTS]; int ticks; int survivors[NL_ROBOTS]; } RoundRecord;
typedef struct {
    Arena arena;
    Bot bot;                         /* robot 1: the native opponent */
    Bot first; int first_dead;       /* robot 0 when it is a native bot too (Lanes.first_kind >= 0): a bot-vs-bot battle */
    Knowledge knowledge;
    Intent learner, *intents[NL_ROBOTS];
    int opponent_dead, in_round, steps, total_turns;
    double last_score, last_energy_me, last_energy_rivals, ep_return; long ep_ticks;
    RoundRecord *rounds; int n_rounds;
} Lane;
typedef struct {
    int n, action_repeat, reward_energy, max_cycles, finish_rounds, bot_kind, learner_advanced;
    int first_kind;                  /* -1: robot 0 is the learner; else robot 0's native bot */
    double width, height, cooling_rate; long inactivity_time; int rounds;
    double diagonal;                 /* math.hypot(width, height), the observation's distance scale */
    Lane *lanes;
    float *obs; double *rewards; uint8_t *terminated, *truncated, *won; double *episode_return; int64_t *episode_length, *episode_ticks;
} Lanes;

static void energies(const Arena *a, double *me, double *rivals) {
    int i; *me = a->bodies[0].energy; *rivals = 0.0;
    for (i = 1; i < a->n; i++) if (a->bodies[i].alive) *rivals += a->bodies[i].energy;
}
/* RoundLoop.tick's step of one driven robot: its status and events, or its death */
static int drive(Lane *lane, int i, Bot *bot, int *dead) {
    Arena *a = &lane->arena; Body *b = &a->bodies[i];
    if (b->alive) {
        bot_update(bot, a, b, &b->events);
        bot_advance(bot, a->width, a->height);
        if (bot->overflow) return -3;
    } else if (!*dead) {
        *dead = 1;
        lane->intents[i] = NULL;
        bot_status(bot, a, b);                        /* BotDriver.died: the status of its death, then on_death */
        bot_died(bot);
    }
    return 0;
}
/* RoundLoop.tick: the arena's tick, then each driven robot's status and events, in robot order */
static int round_tick(Lane *lane, int first_driven) {
    int rc = arena_tick(&lane->arena, lane->intents);
    if (rc) return rc;
    if (first_driven && (rc = drive(lane, 0, &lane->first, &lane->first_dead))) return rc;
    return drive(lane, 1, &lane->bot, &lane->opponent_dead);
}
static void lane_start_round(Lanes *L, int i) {
    Lane *lane = &L->lanes[i]; Arena *a = &lane->arena;
    arena_start_round(a);
    lane->intents[0] = NULL;
    if (L->first_kind >= 0) {
        bot_start_round(&lane->first, a, &a->bodies[0]);
        lane->intents[0] = &lane->first.cmd; lane->first_dead = 0;
    }
    bot_start_round(&lane->bot, a, &a->bodies[1]);
    lane->intents[1] = &lane->bot.cmd;
    lane->opponent_dead = 0; lane->in_round = 1;
    memset(&lane->knowledge, 0, sizeof lane->knowledge);
    lane->steps = 0; lane->last_score = 0.0;
    energies(a, &lane->last_energy_me, &lane->last_energy_rivals);
    lane->ep_return = 0.0; lane->ep_ticks = 0;
    knowledge_values(&lane->knowledge, a, &a->bodies[0], L->diagonal, 0, L->obs + 33 * (size_t)i);
}
/* RoundLoop.finish: the round's scores as frozen at the last death */
static void lane_end_round(Lanes *L, int i) {
    Lane *lane = &L->lanes[i]; Arena *a = &lane->arena; RoundRecord *r; int k;
    lane->total_turns += a->time;
    if (lane->n_rounds < L->rounds) {
        r = &lane->rounds[lane->n_rounds++];
        for (k = 0; k < a->n; k++) {
            r->scores[k] = a->has_final ? a->final_scores[k] : a->bodies[k].score;
            r->survivors[k] = a->bodies[k].alive;
        }
        r->ticks = a->time;
    }
    lane->in_round = 0;
}
/* Lanes.new_battle: a fresh arena (its random.Random state given), a fresh opponent, the first round */
static void lane_new_battle(Lanes *L, int i, const uint32_t *mt, int index) {
    Lane *lane = &L->lanes[i]; Arena *a = &lane->arena; Bullet *keep = a->bullets; int cap = a->cap_bullets;
    if (lane->in_round) lane_end_round(L, i);
    memset(a, 0, sizeof *a);
    a->bullets = keep; a->cap_bullets = cap;
    a->width = L->width; a->height = L->height; a->cooling_rate = L->cooling_rate; a->inactivity_time = L->inactivity_time;
    a->rounds = L->rounds; a->n = NL_ROBOTS; a->round_num = -1; a->round_over = 1;
    memcpy(a->rng.mt, mt, sizeof a->rng.mt); a->rng.index = index;
    a->bodies[0].advanced = L->first_kind >= 0 ? BOT_ADVANCED[L->first_kind] : L->learner_advanced;
    a->bodies[1].advanced = BOT_ADVANCED[L->bot_kind];
    memset(&lane->bot, 0, sizeof lane->bot); lane->bot.kind = L->bot_kind;
    memset(&lane->first, 0, sizeof lane->first); lane->first.kind = L->first_kind >= 0 ? L->first_kind : 0;
    lane->total_turns = 0; lane->n_rounds = 0;
    lane_start_round(L, i);
}
static int lane_restart_round(Lanes *L, int i) {     /* 1: started the next round; 0: the battle is over */
    Lane *lane = &L->lanes[i];
    if (lane->arena.round_num + 1 >= L->rounds) return 0;
    if (lane->in_round) lane_end_round(L, i);
    lane_start_round(L, i);
    return 1;
}
static double lane_reward(Lanes *L, Lane *lane) {
    Arena *a = &lane->arena;
    if (!L->reward_energy) {
        double total = score_total(&a->bodies[0].score), r = total - lane->last_score;
        lane->last_score = total; return r;
    } else {
        double me, rivals, r; energies(a, &me, &rivals);
        r = (me - lane->last_energy_me) + (lane->last_energy_rivals - rivals);
        lane->last_energy_me = me; lane->last_energy_rivals = rivals; return r;
    }
}
/* robozoo.arena.pettingzoo_env.box_command: one Box action in Robocode units (np.clip's bounds, NaN: no command) */
static inline double np_clip(double x, double lo, double hi) { x = lo >= x ? lo : x; return hi <= x ? hi : x; }
static void box_command(const double *in, int normalized, double *out) {
    static const double LOW[6] = {-1000.0, -360.0, -360.0, -360.0, 0.0, 0.0};
    static const double HIGH[6] = {1000.0, 360.0, 360.0, 360.0, MAX_BULLET_POWER, MAX_VELOCITY};
    static const double NAN_DEFAULT[6] = {0.0, 0.0, 0.0, 0.0, 0.0, MAX_VELOCITY};
    double v[6]; int k;
    for (k = 0; k < 6; k++) v[k] = in[k];
    if (normalized) {
        for (k = 0; k < 6; k++) if (v[k] == v[k]) v[k] = np_clip(v[k], -1.0, 1.0);
        v[0] *= 100.0; v[1] *= MAX_TURN_RATE; v[2] *= GUN_TURN_RATE; v[3] *= RADAR_TURN_RATE;
        v[4] = v[4] <= 0 ? 0.0 : 0.1 + 2.9 * v[4];
        v[5] = 4.0 * (v[5] + 1.0);
    }
    for (k = 0; k < 6; k++) out[k] = v[k] != v[k] ? NAN_DEFAULT[k] : np_clip(v[k], LOW[k], HIGH[k]);
}

/* Lanes._step_lane for a Box learner: the action's six numbers re-issued for action_repeat ticks */
static int lane_step(Lanes *L, int i, const double *act) {
    Lane *lane = &L->lanes[i]; Arena *a = &lane->arena; Body *body = &a->bodies[0];
    double reward = 0.0; int ticks = 0, flags = 0, term, trunc, rc, k, won;
    Intent *c = &lane->learner;
    intent_defaults(c);
    c->distance = act[0]; c->body_turn = act[1]; c->gun_turn = act[2]; c->radar_turn = act[3];
    c->fire_power = act[4]; c->max_velocity = act[5];
    lane->intents[0] = c;
    for (;;) {
        if ((rc = round_tick(lane, 0))) return rc;
        ticks++;
        if (body->events.n) { flags |= event_flags(&body->events); knowledge_learn(&lane->knowledge, body, &body->events); }
        reward += lane_reward(L, lane);
        if (a->round_over || !body->alive) break;
        if (ticks >= L->action_repeat) break;
    }
    lane->steps += 1;
    term = !body->alive || a->round_over;
    trunc = !term && L->max_cycles > 0 && lane->steps >= L->max_cycles;
    lane->ep_return += reward; lane->ep_ticks += ticks;
    L->rewards[i] = reward; L->terminated[i] = (uint8_t)term; L->truncated[i] = (uint8_t)trunc;
    knowledge_values(&lane->knowledge, a, body, L->diagonal, flags, L->obs + 33 * (size_t)i);
    if (term || trunc) {
        lane->intents[0] = NULL;
        L->episode_return[i] = lane->ep_return; L->episode_length[i] = lane->steps; L->episode_ticks[i] = lane->ep_ticks;
        won = body->alive;
        for (k = 1; k < a->n; k++) if (a->bodies[k].alive) won = 0;
        L->won[i] = (uint8_t)won;
        if (term && !a->round_over && L->finish_rounds)
            while (!a->round_over) if ((rc = round_tick(lane, 0))) return rc;
        lane_end_round(L, i);
    }
    return 0;
}

/* play_battle's round loop for a bot-vs-bot lane (after lane_new_battle): every round to the end */
static int lane_play_battle(Lanes *L, int i) {
    Lane *lane = &L->lanes[i]; int rc;
    for (;;) {
        while (!lane->arena.round_over) if ((rc = round_tick(lane, 1))) return rc;
        lane_end_round(L, i);
        if (lane->arena.round_num + 1 >= L->rounds) return 0;
        lane_start_round(L, i);
    }
}

#endif
