# The paper's robot standing under `controller: {type: balance}` (docs/controllers.md), with the
# paper's servos and gains: pushed forward on the torso by 100 N for 0.2 s (20 N·s, the issue's
# target) at t = 1.5 s, far more than its ankles and hips hold, it takes a capture step (Pratt
# et al. 2006), brings the other foot beside it and stands again.
#   bipedsim run examples/scenarios/balance_push.yaml
# Try: --set 'pushes.0.force_N=[50, 0]' (10 N·s: held without a step),
#      --set 'pushes.0.force_N=[-100, 0]' (backward: a step back),
#      --set controller.step_margin_m=10 (no step: the push fells it)
name: balance_push
description: The paper's robot standing by capture-point balance, pushed 20 N·s; steps and stands.
model: ../models/paper_biped.yaml
duration_s: 6
output: {rate_hz: 500}
initial:
  q:
    z_hip: 0.85        # standing: soles on the ground, all angles 0
servos:
  gains: {kp: 241, kd: 110, ki: 55}   # the paper's (the default, written out)
controller: {type: balance}
pushes:
  - {body: torso, point_m: [0, 0.25], force_N: [100, 0], start_s: 1.5, end_s: 1.7}
fall: {min_hip_height_m: 0.6, max_pitch_rad: 0.5}
