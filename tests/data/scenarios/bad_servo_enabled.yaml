# error: line 6: enabled is true or false
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
servos:
  enabled: sometimes
