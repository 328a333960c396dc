# error: line 4: dt_s must be positive
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator: {type: rk4, dt_s: -1.0e-3}
