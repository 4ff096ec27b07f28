"""The physical world: field, lines, goals, beacons, ball, and the composer of robots into one model.

`arena.dimensions` is pure Python (no MuJoCo); import the MuJoCo parts by module.
"""
