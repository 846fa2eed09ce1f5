"""satfmu: satellite attitude determination from an Earth sensor and a magnetometer.

The library is plain Python (``math`` for the scalar path used inside FMU steps,
``numpy`` for the vectorised analysis path) and holds no FMI code; the FMI wrappers
live in ``satfmu.fmi`` and in the slave scripts under ``fmu_src/<Model>/``.

Conventions (see README): orbital frame O = (X0 along-track, Y0 orbit normal,
Z0 zenith); ``C_BO`` maps O components to body components; 3-2-1 Euler angles
(yaw about Z0, pitch, roll); quaternions scalar-first; SI units everywhere.
"""

__version__ = "0.1.0"
