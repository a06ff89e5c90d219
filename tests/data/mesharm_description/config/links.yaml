# masses [kg] and dimensions of mesharm's links (lengths with units, as xacro reads them)
base: {mass: 4.0, x: 0.2, y: 0.2, z: !millimeters 100}
upper_arm: {mass: 2.0, radius: 0.04, length: 0.3}
forearm: {mass: 1.2, radius: 0.035, length: !millimeters 250}
hand: {mass: 0.5, x: 0.08, y: 0.06, z: 0.04}
