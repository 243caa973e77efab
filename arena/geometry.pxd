# Types for compiling geometry.py into the native core (setup.py); the hit tests are geometry.py.
from robozoo.arena cimport libm, rules

cpdef bint boxes_overlap(double x1, double y1, double x2, double y2)
cpdef bint box_intersects_segment(double cx, double cy, double x1, double y1, double x2, double y2)
cpdef bint segments_intersect(double ax, double ay, double bx, double by,
                              double cx, double cy, double dx, double dy)
cdef double _heading_to(double x, double y, double px, double py)
cdef bint _within_sweep(double heading, double start, double extent)
cpdef bint sector_intersects_box(double x, double y, double radius, double start, double extent,
                                 double cx, double cy)
cdef (bint, double, double) _clip(double p, double q, double t0, double t1)
cdef bint _corner_in_sweep(double x, double y, double r2, double px, double py, double start, double extent)
cdef bint _arc_crosses_edge(double x, double y, double r, double ax, double ay, double bx, double by,
                            double start, double extent)
