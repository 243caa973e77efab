# Types for compiling values.py into the native core (setup.py); the value rules are values.py.
cpdef double number(object value, double default, double low, double high, bint allow_inf=*)
cpdef bint flag(object value)
cpdef object heading(object value)
