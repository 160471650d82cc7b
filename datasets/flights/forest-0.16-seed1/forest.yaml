# eva scenario: a map, its bounds and resolution, a start and a goal (metres).
name: forest-d0.16-s1
map: forest.pcd
bounds: {min: [-20, -2.5, 0], max: [20, 2.5, 3]}
resolution: 0.1
start: [-19, 0, 1]
goal: [19, 0, 1]
generator:
  clear_radius: 1.5
  density: 0.16
  kind: forest
  max_radius: 0.3
  min_gap: 0.8
  min_radius: 0.15
  pillars: 32
  seed: 1
