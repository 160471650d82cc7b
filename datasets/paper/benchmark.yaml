# The paper's benchmark (Sec. V-B, Table II, Fig. 6): EVA against SDDM on
# the same references, 3 m/s, on 40 x 5 m random forests at 0.04, 0.16,
# 0.28 and 0.40 pillars per m^2 and on a narrow gate map. Each seed draws
# another forest (the gate map is fixed; there the seed draws the vehicle's
# state-estimation noise). Range sensing (5 m, front half-space) and the
# quadrotor vehicle, as the authors' simulator. Variants: EVA (eva's default
# profile), EVA without EASA, SDDM, and the `original` profile. The paper's flight times are
# given per variant for the table; its maps are not published (eva's
# assumptions: docs/results/README.md).
#   eva ablate datasets/paper/benchmark.yaml --jobs 2 --keep-flights --plot --out out/paper
name: paper-benchmark
seeds: 20
scenarios:
  - name: forest-0.04
    generator: {kind: forest, density: 0.04}
    sensing: range
    vehicle: quadrotor
    paper_flight_time_s: {eva: 19.28, sddm: 20.74}
  - name: forest-0.16
    generator: {kind: forest, density: 0.16}
    sensing: range
    vehicle: quadrotor
    paper_flight_time_s: {eva: 25.02, sddm: 29.50}
  - name: forest-0.28
    generator: {kind: forest, density: 0.28}
    sensing: range
    vehicle: quadrotor
    paper_flight_time_s: {eva: 31.04, sddm: 40.05}
  - name: forest-0.40
    generator: {kind: forest, density: 0.40}
    sensing: range
    vehicle: quadrotor
    paper_flight_time_s: {eva: 33.01, sddm: 42.90}
  - name: gate
    generator: {kind: gate, gate_width: 1.0, gate_height: 2.0, gate_offset: 1.5}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.02, velocity_mps: 0.05}
    paper_flight_time_s: {eva: 32.99, sddm: 42.71}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
  - {name: sddm, config: {planner: {kind: sddm}}}
  # The authors' released planner's rules (docs/original-planner.md).
  - {name: original, config: {planner: {profile: original}}}
