# Types for compiling engine.py into the native core (setup.py). The tick itself is engine.py;
# this file only says which names are C doubles, ints and flags, and which methods are C calls.
cimport cython
from robozoo.arena cimport geometry, libm, rules, values

cdef double _PI, _TWO_PI, _HALF_PI, _HALF
cdef double _MAX_TURN_RATE_RAD, _GUN_TURN_RATE_RAD, _RADAR_TURN_RATE_RAD

cdef double _box(double c) noexcept
cdef double _deg(double rad) noexcept
cdef double _deg_abs(double rad) noexcept
cdef double _abs_angle(double a) noexcept
cdef double _rel_angle(double a) noexcept
cdef double _near_abs_angle(double a) noexcept
cdef double _limited(double remaining, double rate) noexcept
cdef double _stopping_distance(double velocity)
cdef void _shuffle(object rng, list items)
cdef void _disable(Body b) noexcept


cdef class Body:
    cdef public int index, place
    cdef public object name, score, fire_assist_heading
    cdef public bint advanced, adjust_gun, adjust_radar_body, adjust_radar_gun, scan
    cdef public bint alive, in_collision, overdriving, halted, turned_radar_with_gun
    cdef public double x, y, heading, gun_heading, radar_heading, velocity, energy, gun_heat
    cdef public double distance, body_turn, gun_turn, radar_turn, max_velocity, max_turn_rate
    cdef public double fire_power, last_heading, last_gun_heading, last_radar_heading, box_x, box_y
    cdef public double heading_rad, gun_heading_rad, radar_heading_rad
    cdef public double body_turn_rad, gun_turn_rad, radar_turn_rad, max_turn_rate_rad
    cdef public double last_heading_rad, last_gun_heading_rad, last_radar_heading_rad
    cdef public list events, scanned_headings
    cdef public dict damage_to


cdef class Bullet:
    cdef public Body owner
    cdef public double power, heading, heading_rad, x, y, last_x, last_y, dx, dy
    cdef public bint active
    cdef public object info


cdef class Arena:
    cdef public object config, rng, final_scores
    cdef public list bodies, bullets
    cdef public dict by_name
    cdef public long time, round_num, end_timer, inactive_turns
    cdef public bint round_over
    cdef public double inactivity_energy, width, height, cooling_rate
    cdef public long inactivity_time

    @cython.locals(b=Body, zap=double)
    cpdef list tick(self, list intents)
    @cython.locals(o=Body)
    cpdef object status(self, Body b)
    cdef void _load(self, Body b, object c)
    cdef void _fire(self, Body b)
    @cython.locals(bl=Bullet, other=Bullet, b=Body, victim=Body, r=double, width=double, height=double)
    cdef void _move_bullets(self)
    @cython.locals(owner=Body, damage=double, dealt=double)
    cdef void _bullet_hit(self, Bullet bl, Body victim)
    cdef void _move_robot(self, Body b, double zap)
    cdef void _turn_body(self, Body b)
    cdef void _turn_gun(self, Body b)
    cdef void _turn_radar(self, Body b)
    cdef void _move(self, Body b)
    @cython.locals(width=double, height=double)
    cdef void _check_walls(self, Body b)
    @cython.locals(other=Body, angle=double, bearing=double, v=double, h=double)
    cdef void _check_rams(self, Body b)
    cdef void _zap(self, Body b, double amount)
    cdef void _set_energy(self, Body b, double energy, bint counts_as_activity)
    cdef void _kill(self, Body b)
    @cython.locals(d=Body, other=Body)
    cdef void _handle_deaths(self)
    @cython.locals(b=Body)
    cdef void _shutdown_turn(self, list alive)
    @cython.locals(other=Body, dx=double, dy=double, bearing=double, start=double, extent=double)
    cdef void _scan(self, Body b)
