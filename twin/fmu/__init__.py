"""The optimizer as an FMI co-simulation FMU, a plant model FMU, and a co-simulation master.

Every FMU is native C (``twin/native``), compiled at build time for one or more platforms;
the importing host needs no Python. The modules, in their one import direction (each imports
only those above it):

========================= ==================================================
``variables``, ``plant``,  the variable tables (names, units, bounds, dependencies), the
``motion``                 plant model in Python, the motion load: the one source
``description``            modelDescription.xml and buildDescription.xml
``ctable``, ``cfixture``   the variable table and the fixture's constants as C
``sources``                the ``sources/`` files, the hidden-visibility wrappers, the token
``compiler``               the platforms, zig and the host compiler, universal Mac binaries
``native``                 the binaries of one FMU, per platform, and its zip
``host``                   one FMU instance through fmpy (FMI 2.0 or 3.0), by name
``crosscheck``             the build-time check against the Python API, cross-check files,
                           fmpy validation, the cross-check repository layout
``documentation``          documentation/index.html and its plot
``models``                 what the optimizer and the plant contribute to a build
``build``                  build and validate FMUs
``cosim``                  the master coupling plant to optimizer, CSV, Rerun hook
``ssp``                    the System Structure and Parameterization package (SSP 1.0)
========================= ==================================================
"""

from ..errors import FmuError
from .build import build_optimizer_fmu, build_plant_fmu, validate
from .motion import motion_wrench, shell_inertia
from .plant import TransportRoll
from .variables import Variable, optimizer_variables

__all__ = [
    "FmuError",
    "TransportRoll",
    "Variable",
    "build_optimizer_fmu",
    "build_plant_fmu",
    "motion_wrench",
    "optimizer_variables",
    "shell_inertia",
    "validate",
]
