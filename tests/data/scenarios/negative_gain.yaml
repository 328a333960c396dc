# error: line 6: a negative ground gain
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
ground:
  gains: {kp: 1.8e6, kd: -3e4}
