# error: line 4: duration_s given twice
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
duration_s: 2
integrator: {dt_s: 1.0e-3}
