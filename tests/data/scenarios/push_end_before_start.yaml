# error: line 10: a push must end after it starts
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
pushes:
  - body: torso
    point_m: [0, 0.25]
    force_N: [50, 0]
    start_s: 0.5
    end_s: 0.4
