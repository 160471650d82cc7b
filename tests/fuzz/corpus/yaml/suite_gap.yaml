# The paper's indoor test (Sec. V-C): a narrow full-height gap in a wall,
# off the centre line, and a block right behind it, so that the vehicle must
# turn after passing the gap. Range sensing, quadrotor vehicle with
# state-estimation noise (position and velocity, per control step). The
# paper's claim: with EASA the vehicle slows down towards the obstacles and
# survives; without EASA it crashes more often.
#   eva ablate datasets/ablation/gap.yaml --out out/gap
name: gap
seeds: 10
scenarios:
  - name: gap-0.9
    generator: {kind: gap, gap_width: 0.9, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.03, velocity_mps: 0.05}
  - name: gap-1.0-block-1.0
    generator: {kind: gap, gap_width: 1.0, block_distance: 1.0, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.03, velocity_mps: 0.05}
  - name: gap-1.2-block-0.8
    generator: {kind: gap, gap_width: 1.2, block_distance: 0.8, size: [16, 6, 3]}
    sensing: range
    vehicle: quadrotor
    noise: {position_m: 0.05, velocity_mps: 0.1}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
