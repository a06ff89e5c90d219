"""`python -m robodyn` runs the command-line interface."""

from robodyn.cli import main

main()
