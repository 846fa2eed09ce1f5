"""FMI side of satfmu: the slave framework the FMU scripts build on, unit
definitions, the modelDescription finisher and the fmpy-based tools.

Nothing in here computes attitude; the algorithms are in the parent package.
"""
