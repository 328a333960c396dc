# Bad: body 'leg' has no 'mass_kg'.
name: bad_example
bodies:
  - name: trunk
    mass_kg: 10
    com_m: [0, 0.25]
    inertia_kgm2: 0.2
  - name: leg
    com_m: [0, -0.2]
    inertia_kgm2: 0.07
joints:
  - name: base
    type: planar
    parent: world
    child: trunk
  - name: hip
    type: revolute
    parent: trunk
    child: leg
points:
  - name: foot
    body: leg
    position_m: [0, -0.4]
