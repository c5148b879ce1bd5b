"""The time-stepping engine, apart from its models.

Generic numerics for the index-1 DAE ``M z' = f(z)`` of a semi-discretised free-boundary
problem whose Jacobian is banded with a border: what a model supplies
(:mod:`~neurogel.engine.protocol`), the ESDIRK tableaus (:mod:`~neurogel.engine.tableaus`),
the bordered banded LU (:mod:`~neurogel.engine.linalg`), the Python reference stepper with its
step-size control (:mod:`~neurogel.engine.stepper`) and the compiled stepper built from a
model's own kernels (:mod:`~neurogel.engine.compiled`).  Nothing here knows which model runs.
"""
