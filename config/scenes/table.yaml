# table: a mesh obstacle (config/scenes/meshes/table.obj, written by scripts/make_table_mesh.py),
# a table top at z 0.43..0.45 on four legs, in the training workspace. Paths go over the top or
# under it, between the legs.
name: table
workspace: {min: [0.3, -0.25, 0.3], max: [0.5, 0.25, 0.6]}
obstacles:
  - {type: mesh, file: meshes/table.obj}
queries:
  - {name: across, start: [0.4, -0.2, 0.5], goal: [0.4, 0.2, 0.5]}
  - {name: over, start: [0.4, -0.2, 0.44], goal: [0.4, 0.2, 0.44]}
  - {name: under, start: [0.4, -0.2, 0.36], goal: [0.4, 0.2, 0.36]}
