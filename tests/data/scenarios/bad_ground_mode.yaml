# error: line 6: no ground mode 'soft'
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
ground:
  mode: soft
