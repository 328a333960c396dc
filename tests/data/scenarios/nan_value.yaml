# error: line 3: NaN is not allowed
model: ../../../examples/models/triple_pendulum.yaml
duration_s: .nan
integrator: {dt_s: 1.0e-3}
