# The paper's forest benchmark (Sec. V-B): 40 x 5 m random forests at the four
# densities, flown with and without EASA. Each seed draws another forest.
# Range sensing (5 m, front half-space) and the quadrotor vehicle, as the
# authors' simulator.
#   eva ablate datasets/ablation/forest.yaml --out out/forest
name: forest
seeds: 10
scenarios:
  - {name: forest-0.04, generator: {kind: forest, density: 0.04}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.16, generator: {kind: forest, density: 0.16}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.28, generator: {kind: forest, density: 0.28}, sensing: range, vehicle: quadrotor}
  - {name: forest-0.40, generator: {kind: forest, density: 0.40}, sensing: range, vehicle: quadrotor}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
