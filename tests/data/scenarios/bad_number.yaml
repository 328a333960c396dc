# error: line 6: dt_s is not a number
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator:
  type: rk4
  dt_s: one millisecond
