"""Environment models: ICAO standard atmosphere and Dryden turbulence."""

from freewing.environment.atmosphere import (
    ISA_CORE_MAX_ALTITUDE,
    ISA_CORE_MIN_ALTITUDE,
    ISA_MAX_ALTITUDE,
    ISA_MIN_ALTITUDE,
    isa,
    isa_core,
    isa_density_core,
)
from freewing.environment.turbulence import (
    Dryden,
    DrydenKernelArrays,
    dryden_blocks_core,
    dryden_ned_core,
    dryden_record,
    dryden_sample_core,
    dryden_step_core,
)

__all__ = [
    "ISA_CORE_MAX_ALTITUDE",
    "ISA_CORE_MIN_ALTITUDE",
    "ISA_MAX_ALTITUDE",
    "ISA_MIN_ALTITUDE",
    "Dryden",
    "DrydenKernelArrays",
    "dryden_blocks_core",
    "dryden_ned_core",
    "dryden_record",
    "dryden_sample_core",
    "dryden_step_core",
    "isa",
    "isa_core",
    "isa_density_core",
]
