# Bad: 'leg' hangs from 'arm', which no joint attaches; 'leg' is listed first.
name: bad_example
bodies:
  - name: trunk
    mass_kg: 10
    com_m: [0, 0.25]
    inertia_kgm2: 0.2
  - name: leg
    mass_kg: 5
    com_m: [0, -0.2]
    inertia_kgm2: 0.07
  - name: arm
    mass_kg: 1
    com_m: [0, 0]
    inertia_kgm2: 0.01
joints:
  - name: base
    type: planar
    parent: world
    child: trunk
  - name: hip
    type: revolute
    parent: arm
    child: leg
points:
  - name: foot
    body: leg
    position_m: [0, -0.4]
