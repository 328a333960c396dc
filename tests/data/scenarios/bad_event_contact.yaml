# error: line 6, the contact signal is on or off
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
events:
  - {time_s: 0.5, foot: foot_r, contact: maybe}
