# error: line 5, column 27: 'dt' is not a key of integrator
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator:
  {type: rk4, dt_s: 1e-3, dt: 1.0e-3}
