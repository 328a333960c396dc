# error: line 5: this pendulum has no points to touch the ground with
model: single_pendulum_model.yaml
duration_s: 1
integrator: {type: rk4, dt_s: 1.0e-3}
ground: {enabled: true}
