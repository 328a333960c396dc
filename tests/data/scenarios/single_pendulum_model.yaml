# One rod on a hinge, and no points: a model the ground cannot touch.
name: single_pendulum
bodies:
  - {name: rod, mass_kg: 1, com_m: [0, -0.25], inertia_kgm2: 0.020833333333333332}
joints:
  - {name: hinge, type: revolute, parent: world, child: rod, origin_m: [0, 1], actuated: false}
