# The fidelity suite: eva's two profiles on the scenes on which the authors'
# released planner was measured (README.md), with perfect tracking and the
# whole map known, EASA on and off. paper_flight_time_s holds the released
# code's flight times (README.md: their source and conditions) for the
# `original` variants; ctest checks that those fly within 5 % of them
# (tests/cli/cli_fidelity_test.cc).
#   eva ablate datasets/fidelity/suite.yaml --out out/fidelity
name: fidelity
seeds: 1
scenarios:
  - name: free
    map: free.yaml
    start: [-10, 0, 1]
    goal: [10, 0, 1]
    sensing: full
    vehicle: ideal
    paper_flight_time_s: {original: 7.30, original-no-easa: 7.30}
  - name: corridor
    map: corridor.yaml
    start: [-10, 0, 1]
    goal: [10, 0, 1]
    sensing: full
    vehicle: ideal
    paper_flight_time_s: {original: 10.45, original-no-easa: 7.25}
  - name: pillar
    map: pillar.yaml
    start: [-10, 0, 1]
    goal: [10, 0, 1]
    sensing: full
    vehicle: ideal
    paper_flight_time_s: {original: 8.35, original-no-easa: 7.35}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
  - {name: original, config: {planner: {profile: original}}}
  - {name: original-no-easa, config: {planner: {profile: original}, mpcc: {use_easa: false}}}
