# Types for compiling battle.py into the native core (setup.py).
from robozoo.arena cimport rules
