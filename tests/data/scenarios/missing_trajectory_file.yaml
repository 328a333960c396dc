# error: line 5: the trajectory file does not exist
model: ../../../examples/models/paper_biped.yaml
duration_s: 1
integrator: {type: cvode}
trajectory: {file: no_such_walk.csv}
