# The triple pendulum spun at 300 rad/s with a 10 ms RK4 step: far outside RK4's stability
# region, so the state overflows within a few steps. Used to check that a run that diverges
# stops with exit code 3, names the coordinate and the time, and keeps its log.
model: ../../../examples/models/triple_pendulum.yaml
duration_s: 1
integrator: {type: rk4, dt_s: 0.01}
output: {rate_hz: 100}
initial:
  qd: {hinge_2: 300}
