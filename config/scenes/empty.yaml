# empty: the workspace of the shipped scenes with no obstacle. The scene-free baseline model is
# trained on its straight lines (models/README.md, "One model for every scene").
name: empty
workspace: {min: [0.3, -0.25, 0.3], max: [0.5, 0.25, 0.6]}
end_effector_radius: 0.0
obstacles: []
