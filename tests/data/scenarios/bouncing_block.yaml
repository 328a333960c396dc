# The block dropped 10 cm on a springy ground that cannot pull (no damping, no integral): it
# bounces back up, again and again.
model: bouncing_block_model.yaml
duration_s: 1.5
integrator: {type: cvode, rtol: 1.0e-8, atol: 1.0e-10}
output: {rate_hz: 1000}
initial:
  q: {z: 0.1}
ground:
  mode: no_pull
  gains: {kp: 1.0e5, kd: 0, ki: 0}
fall: {min_hip_height_m: null, max_pitch_rad: null}   # a block on the ground has not fallen
