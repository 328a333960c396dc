# A valid short stand for tests: the paper's biped standing (soles on the ground), its left foot's
# contact signal switched off at 0.1 s and on again at 0.15 s, and a push on the torso.
model: ../../../examples/models/paper_biped.yaml
duration_s: 0.3
integrator: {type: cvode, rtol: 1.0e-6, atol: 1.0e-9}
output: {rate_hz: 1000}
initial:
  q: {z_hip: 0.85}
events:
  - {time_s: 0.1, foot: foot_l, contact: off}
  - {time_s: 0.15, foot: foot_l, contact: on}
pushes:
  - {body: torso, point_m: [0, 0.25], force_N: [20, 0], start_s: 0.2, end_s: 0.25}
