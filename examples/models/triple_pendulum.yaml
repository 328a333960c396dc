# A triple pendulum: three uniform rods (1 kg, 0.5 m) hanging from a fixed pivot 1.8 m above the
# ground, joined by frictionless hinges. No motors: a chaotic passive chain, the smallest model
# that shows what bipedsim integrates. Conventions as in paper_biped.yaml: plane x-z, z up,
# angles about +y (a positive angle turns +x toward -z), every angle 0 when hanging straight down.
# q = [hinge_1, hinge_2, hinge_3]: each rod's angle relative to the one above (hinge_1: to the
# vertical).
name: triple_pendulum
gravity_mps2: 9.81

bodies:
  - name: rod_1
    mass_kg: 1
    com_m: [0, -0.25]
    inertia_kgm2: 0.020833333333333332      # 1 * 0.5^2 / 12
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.5], radius_m: 0.02}
  - name: rod_2
    mass_kg: 1
    com_m: [0, -0.25]
    inertia_kgm2: 0.020833333333333332
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.5], radius_m: 0.02}
  - name: rod_3
    mass_kg: 1
    com_m: [0, -0.25]
    inertia_kgm2: 0.020833333333333332
    shape: {type: segment, from_m: [0, 0], to_m: [0, -0.5], radius_m: 0.02}

joints:
  - name: hinge_1                 # the fixed pivot
    type: revolute
    parent: world
    child: rod_1
    origin_m: [0, 1.8]
    actuated: false
  - name: hinge_2
    type: revolute
    parent: rod_1
    child: rod_2
    origin_m: [0, -0.5]
    actuated: false
  - name: hinge_3
    type: revolute
    parent: rod_2
    child: rod_3
    origin_m: [0, -0.5]
    actuated: false

points:
  - {name: tip, body: rod_3, position_m: [0, -0.5]}
