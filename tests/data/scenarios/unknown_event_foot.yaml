# error: line 7: 'hand' is no body of the model
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
events:
  - {time_s: 0.5, foot: foot_l, contact: off}
  - {time_s: 0.6, foot: hand, contact: on}
