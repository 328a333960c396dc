# A valid short scenario for tests: 0.5 s of the triple pendulum, logged at 100 Hz.
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 0.5
integrator: {type: rk4, dt_s: 1.0e-3}
output: {rate_hz: 100}
initial:
  q: {hinge_1: 0.4}
ground: {enabled: false}   # its tip is a point; no ground keeps it passive (energy drift reported)
