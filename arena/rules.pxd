# Types for compiling rules.py into the native core (setup.py); the rules themselves are rules.py.
from robozoo.arena cimport libm

cdef double ACCELERATION, DECELERATION, MAX_VELOCITY, RADAR_SCAN_RADIUS, MIN_BULLET_POWER
cdef double MAX_BULLET_POWER, MAX_TURN_RATE, GUN_TURN_RATE, RADAR_TURN_RATE, ROBOT_HIT_DAMAGE
cdef double ROBOT_HIT_BONUS, ROBOT_SIZE, HALF_ROBOT, BULLET_RADIUS, START_ENERGY, START_GUN_HEAT
cdef double INACTIVITY_ZAP, INACTIVITY_ENERGY_STEP, DISABLED_ENERGY
cdef long WIN_HALT_TICKS, ROUND_END_TICKS, EVENT_MAX_AGE, MAX_SKIPPED_TURNS
cdef double SURVIVAL_SCORE, LAST_SURVIVOR_BONUS_PER_ROBOT, BULLET_KILL_BONUS_FRACTION
cdef double RAM_KILL_BONUS_FRACTION, MAX_TURN_RATE_RAD

cpdef double normalize(double angle)
cpdef double normalize_absolute(double angle)
cpdef double body_turn_rate(double velocity)
cpdef double wall_hit_damage(double velocity)
cpdef double clamp_power(double power)
cpdef double bullet_damage(double power)
cpdef double bullet_hit_bonus(double power)
cpdef double bullet_speed(double power)
cpdef double gun_heat(double power)
cpdef double max_stopping_speed(double distance)
cpdef double new_velocity(double velocity, double distance, double max_velocity)
cdef double _max_decel(double speed)
