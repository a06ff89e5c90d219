"""What a robot file says: URDF XML, its structure, loading, editing, packages, the bundled samples,
SRDF stances, the end effector, xacro (`xacro/`) and meshes (`meshes/`)."""
