planner: {kind: sddm}
mpcc: {use_easa: false, max_speed_mps: 2.0}
sddm: {c2: 4, gain_scale: 3}
reference: {local_range_m: 10, heuristic_weight: 2}
sensing: {mode: range, range_m: 5}
vehicle: {kind: quadrotor, position_noise_m: 0.02, seed: 3}
flight: {body_radius_m: 0.1, max_flight_time_s: 60}
