"""robodyn: a command-line calculator and validator for robot rigid-body dynamics."""

__version__ = "0.1.0"
