"""Writes the meshes of mesharm_description (committed; rerun only to change them).

Each mesh is drawn in its link's frame: base.stl in millimetres (the URDF scales it by
0.001), the others in metres; hand.dae is COLLADA (read through pycollada).

    python tests/data/mesharm_description/make_meshes.py
"""

from pathlib import Path

import trimesh

MESHES = Path(__file__).resolve().parent / "meshes"


def main() -> None:
    base = trimesh.creation.box((200.0, 200.0, 100.0))  # [mm]
    base.apply_translation((0, 0, 50.0))
    base.export(MESHES / "base.stl")
    upper = trimesh.creation.cylinder(radius=0.04, height=0.3, sections=48)
    upper.apply_translation((0, 0, 0.15))
    upper.export(MESHES / "upper_arm.stl")
    forearm = trimesh.creation.cylinder(radius=0.035, height=0.25, sections=48)
    forearm.apply_translation((0, 0, 0.125))
    forearm.export(MESHES / "forearm.obj")
    hand = trimesh.creation.box((0.08, 0.06, 0.04))
    hand.apply_translation((0, 0, 0.02))
    hand.export(MESHES / "hand.dae")


if __name__ == "__main__":
    main()
