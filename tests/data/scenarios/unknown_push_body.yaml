# error: line 6: the paper's biped has no body 'arm'
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
pushes:
  - {body: arm, point_m: [0, 0.1], force_N: [50, 0], start_s: 0.2, end_s: 0.4}
