# error: line 6: the torso is a body but has no contact points
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
events:
  - {time_s: 0.5, foot: torso, contact: off}
