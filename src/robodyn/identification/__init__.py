"""Identification of inertial parameters, friction and rotor inertia from recorded runs; excitation trajectories."""  # noqa: E501
