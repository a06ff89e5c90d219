"""Mesh files a URDF names: resolved, refused, read (`surface`),
by robodyn's own readers (`readers`)."""
