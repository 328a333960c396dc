# error: line 7: no interpolation 'quintic'
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
trajectory:
  file: ../trajectories/good/paper_biped_step.csv
  interpolation: quintic
