# error: line 8: the triple pendulum has no coordinate 'elbow'
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator: {dt_s: 1.0e-3}
initial:
  q:
    hinge_1: 0.2
    elbow: 0.3
