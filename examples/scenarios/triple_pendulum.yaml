# A passive triple pendulum released from a bent pose: chaotic, no contact, no motors.
#   bipedsim run examples/scenarios/triple_pendulum.yaml
# writes results/triple_pendulum/log.csv (time, every angle and rate, energies) and
# results/triple_pendulum/summary.json (completed, steps, wall time, energy drift).
# Try: --set integrator.type=semi_implicit_euler, --set integrator.dt_s=1e-3,
#      --set initial.q.hinge_3=2.5
name: triple_pendulum
description: Passive triple pendulum released from rest at a bent pose.
model: ../models/triple_pendulum.yaml     # relative to this file's folder
duration_s: 10
integrator: {type: rk4, dt_s: 1.0e-4}
output: {rate_hz: 200}
ground: {enabled: false}   # the tip is a model point; without a ground the chain stays passive
initial:
  q: {hinge_1: 1.2, hinge_2: -0.5, hinge_3: 0.8}   # rad; unnamed coordinates start at 0
  qd: {}                                           # rad/s
