# Types for compiling vector.py into the native core (setup.py).
from robozoo.arena cimport rules
