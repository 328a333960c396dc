# error: line 4: there is no integrator rk5
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator: {type: rk5, dt_s: 1.0e-3}
