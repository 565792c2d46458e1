"""SSP 1.0 system files for the master: `hers_io.ssp` with cosim's error family.

The reading and writing live in hers_io, under both the FMU build and the master;
the connection tables in `hers_io.contract`.
"""
from hers_io import ssp as _ssp
from hers_io.contract import IMPLICIT_CONNECTIONS, MEASURED_CONNECTIONS, PLAIN_CONNECTIONS
from hers_io.ssp import SSC_NS, SSD_NS, Connection, System

from .errors import CosimInputError, MissingFileError

__all__ = ["System", "Connection", "PLAIN_CONNECTIONS", "IMPLICIT_CONNECTIONS", "MEASURED_CONNECTIONS", "write_system_ssp",
           "read_ssp", "SSD_NS", "SSC_NS"]


def _cosim_error(e):
    return (MissingFileError if isinstance(e, FileNotFoundError) else CosimInputError)(str(e))


def write_system_ssp(path, fmus, connections=None, name="HersSystem", stop_time=10.0, outputs=None):
    """`hers_io.ssp.write_system_ssp`, raising CosimInputError."""
    try:
        return _ssp.write_system_ssp(path, fmus, connections, name, stop_time, outputs)
    except _ssp.SspError as e:
        raise _cosim_error(e) from None


def read_ssp(path):
    """`hers_io.ssp.read_ssp`, raising MissingFileError (a CosimInputError) for a missing file or FMU."""
    try:
        return _ssp.read_ssp(path)
    except _ssp.SspError as e:
        raise _cosim_error(e) from None
