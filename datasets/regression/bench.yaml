# eva's regression benchmark (ctest runs it: tests/cli/cli_bench_test.cc):
#   eva bench datasets/regression            # compare with baseline.csv
#   eva bench datasets/regression --update-baseline
# Small flights on generated worlds and on a real map (maps/kr_indoor_lab.pcd;
# full and range sensing, both vehicles, with and without EASA) and the real
# logs shipped in datasets/logs and datasets/flights.
name: regression
seeds: 2
scenarios:
  - name: forest-12m-0.3
    generator: {kind: forest, density: 0.3, size: [12, 5, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.02, velocity_mps: 0.05}
  - name: gate
    generator: {kind: gate, gate_offset: 1.0, size: [12, 5, 3]}
    sensing: full
    vehicle: ideal
  - name: gap-1.2-block-0.8
    generator: {kind: gap, gap_width: 1.2, block_distance: 0.8, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.05, velocity_mps: 0.1}
  - name: indoor-lab
    map: ../../maps/kr_indoor_lab.pcd
    start: [1, -5, 1]
    goal: [2, 6, 1]
    sensing: range
    vehicle: quadrotor
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
logs:
  - {name: euroc-V102, path: ../logs/euroc_V102_groundtruth.csv}
  - {name: rotors-waypoint, path: ../logs/rotors_waypoint_example.bag}
  - {name: eva-forest-0.16, path: ../flights/forest-0.16-seed1/flight.bag}
