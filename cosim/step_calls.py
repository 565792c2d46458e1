"""The FMI functions of a communication step, indexed by the call code the C kernel reports a failure with.

Its own module so that the kernel's loader and the step loop both read it and neither imports the other
for it.
"""

__all__ = ["CALLS"]

#: FMI functions of a step, indexed by the kernel's call code (the order of cosim/step_loop.c's calls).
CALLS = ("fmi2SetReal", "fmi2DoStep", "fmi2GetReal", "fmi2GetBoolean")
