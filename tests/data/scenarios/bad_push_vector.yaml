# error: line 6: force_N is [x, z]
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
pushes:
  - {body: torso, force_N: [50, 0, 1]}
