"""User values: units, vectors, coercion of API arguments, the rotor side file."""
