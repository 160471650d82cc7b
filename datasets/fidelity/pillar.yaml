# The pillar fidelity scene (README.md).
name: pillar
map: pillar.pcd
bounds: {min: [-12, -4, 0], max: [12, 4, 3]}
resolution: 0.1
start: [-10, 0, 1]
goal: [10, 0, 1]
