# error: line 4 has a misspelt key
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
duraton_s: 2
integrator: {type: rk4, dt_s: 1.0e-3}
