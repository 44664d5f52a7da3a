# Experiment B (SPEC §5, paper "Multi-Type Rough Terrain Locomotion"): 6 tasks, the terrain types in
# the paper's index order 0-5 (descending stairs, ascending stairs, uphill slope, downhill slope,
# random rough, flat) at level 2 of 0..3; |v_x*|, |v_y*|, |w_z*| uniform in [0, 1] with a random sign
# (one cell each, so they are constant dimensions of size 1); height scan on, [512, 256, 128]
# networks, 4096 envs, 1500 PPO iterations.
#   herd experiment --task exp_b_terrains --methods lp,alp,plr,lrpc,uniform --seeds 3
# SC is not meaningful here: its range |v_x,max| >= 1 already covers the whole |v_x*| range [0, 1],
# so curriculum.method=sc samples exactly like uniform.
experiment_name: exp_b_terrains
seed: 1
num_envs: 4096
max_iterations: 1500
save_interval: 100

env:
  episode_length_s: 20.0
  decimation: 4
  action_scale: 0.5
  height_scan: true
  # the training recipe of rl/tasks/flat.yaml (measured there): SPEC §1's stiff gains 300 / 5 (and,
  # in code defaults, legged_gym's once-per-policy-step air-time count)
  kp: 300.0
  kd: 5.0
  # flat.yaml's cost curriculum (Hwangbo et al. 2019; measured there): costs times 0.005^(0.99^i)
  penalty_scale_start: 0.005
  penalty_scale_rate: 0.99
  rewards:
    feet_air_time: 4.0  # flat.yaml's measurement (the paper's 2 stubbed its feet at high friction)

tasks:
  vx: {lo: 0.0, hi: 1.0, cells: 1}
  vy: {lo: 0.0, hi: 1.0, cells: 1}
  wz: {lo: 0.0, hi: 1.0, cells: 1}
  terrain: [stairs_down, stairs_up, slope_up, slope_down, rough, flat]
  terrain_level: 2

curriculum:
  method: lp

ppo:
  actor_hidden: [512, 256, 128]
  critic_hidden: [512, 256, 128]
  empirical_normalization: true
  num_threads: 2
  init_noise_std: 0.5  # flat.yaml's measurement
