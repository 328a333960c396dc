# error: line 7: the event comes after the run ends (duration 1 s)
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
events:
  - foot: foot_r
    time_s: 1.5
    contact: off
