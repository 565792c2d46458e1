"""Helpers of the tests: one FMU instance through fmpy (fmi), the native FMUs' raw host (native), the C host on
every platform (platform_host) and a host with nothing but the interpreter (bare_host, run as a script).  What the
benchmarks use too is in the package hosts."""
