# table_octomap: the table of table.yaml as an octomap of 1 cm cells (config/scenes/maps/table.bt,
# written by `ddp octomap --scene config/scenes/table.yaml --resolution 0.01 --out config/scenes/maps/table.bt`).
name: table_octomap
workspace: {min: [0.3, -0.25, 0.3], max: [0.5, 0.25, 0.6]}
obstacles:
  - {type: octomap, file: maps/table.bt}
queries:
  - {name: across, start: [0.4, -0.2, 0.5], goal: [0.4, 0.2, 0.5]}
  - {name: over, start: [0.4, -0.2, 0.44], goal: [0.4, 0.2, 0.44]}
  - {name: under, start: [0.4, -0.2, 0.36], goal: [0.4, 0.2, 0.36]}
