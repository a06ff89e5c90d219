"""Identifying a robot's inertial parameters, friction and rotor inertia from a run.

`regressor` (τ = Y x from Pinocchio's joint-torque regressor, with friction, armature
and offset columns), `base` (base parameters by QR with pivoting, what a run
determines), `fit` (per-joint noise, the physically consistent SDP toward the URDF's
values), `merge` (fixed links merged into the moving body and split back out),
`result` (the `Identification` record), `excitation` (the excitation trajectories
`robodyn excite` writes). `calc/identify.py` reads the runs and writes
the files.
"""
