# The paper's biped (examples/models/paper_biped.yaml) as a passive chain: no motors, no ground
# (both switched off below), released at z_hip = 0.95 m with the legs apart and bent.
# The whole robot falls freely while its legs swing and its pelvis turns; total energy stays
# constant, which summary.json reports as energy_drift_rel.
#   bipedsim run examples/scenarios/paper_biped_swing.yaml
# q = [x_hip, z_hip, pitch, hip_l, knee_l, ankle_l, hip_r, knee_r, ankle_r]
# Signs: positive hip = leg backward, positive knee = shank backward (flexion),
# positive ankle = toe down.
name: paper_biped_swing
description: Paper biped released in mid-air as an unactuated chain, legs apart.
model: ../models/paper_biped.yaml
duration_s: 2
integrator: {type: rk4, dt_s: 1.0e-4}
output: {rate_hz: 200}
servos: {enabled: false}   # a passive chain (servos default to on for every actuated joint)
ground: {enabled: false}   # falling freely (the ground defaults to on for a model with points)
fall: {stop: false}        # it falls by design: run the whole 2 s (a fall otherwise ends a run)
initial:
  q:
    z_hip: 0.95        # m, 10 cm above standing height
    hip_l: -0.6        # left leg forward
    knee_l: 0.5        # left knee bent
    ankle_l: -0.2      # left toe up
    hip_r: 0.3         # right leg back
    knee_r: 0.1
  qd:
    x_hip: 0.5         # m/s forward
    hip_l: 1.0         # rad/s: left leg starts swinging back
