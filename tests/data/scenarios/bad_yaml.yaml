# error: not valid YAML (an unclosed flow map; reported at line 5, where the parser gives up)
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator: {type: rk4, dt_s: 1.0e-3
