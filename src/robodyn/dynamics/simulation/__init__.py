"""Simulation, its one home: the loop and `Plant`, integrators, controllers, references,
stiction, the floating plant and whole-body controllers, the summaries."""
