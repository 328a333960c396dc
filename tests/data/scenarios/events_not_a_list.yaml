# error: line 5: events is a list
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
events: {time_s: 0.5, foot: foot_l, contact: off}
