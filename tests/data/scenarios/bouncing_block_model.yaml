# A 35 kg block free in the plane with one contact point at its centre of mass (the paper's
# ground rig), for the bounce and chatter tests.
name: block
bodies:
  - {name: block, mass_kg: 35, com_m: [0, 0], inertia_kgm2: 0.11666666666666667}
joints:
  - {name: base, type: planar, parent: world, child: block, coordinates: [x, z, pitch]}
points:
  - {name: sole, body: block, position_m: [0, 0], friction: true}
