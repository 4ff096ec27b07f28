"""The physical world: field, lines, goals, beacons, ball, and the composer of robots into one model.

Modules:
- `dimensions`, `colours`, `goals`: pure Python (no MuJoCo), for code that must stay simulator-free.
- `field`: the field and the ball as a `mujoco.MjSpec` (`build_field_spec`).
- `composer`: robots attached to the field, compiled (`compose`, `World`, `robot_prefix`, `kickoff_poses`).

Import the MuJoCo parts by module; this package imports nothing on its own.
"""
