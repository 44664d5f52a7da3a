# Experiment B (SPEC §5, paper "Multi-Type Rough Terrain Locomotion"): 6 tasks, the terrain types in
# the paper's index order 0-5 (descending stairs, ascending stairs, uphill slope, downhill slope,
# random rough, flat) at level 2 of 0..3; |v_x*|, |v_y*|, |w_z*| uniform in [0, 1] with a random sign
# (one cell each, so they are constant dimensions of size 1); height scan on, [512, 256, 128]
# networks, 4096 envs, 1500 PPO iterations.
#   herd experiment --task exp_b_terrains --methods lp,alp,plr,lrpc,uniform --seeds 3
# SC is not meaningful here: its range |v_x,max| >= 1 already covers the whole |v_x*| range [0, 1],
# so curriculum.method=sc samples exactly like uniform.
# Each value that departs from the paper or a default points to its section of docs/recipe.md.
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
  kp: 300.0  # docs/recipe.md#stiff-gains
  kd: 5.0  # docs/recipe.md#stiff-gains
  penalty_scale_start: 0.005  # docs/recipe.md#cost-curriculum
  penalty_scale_rate: 0.99  # docs/recipe.md#cost-curriculum
  rewards:
    feet_air_time: 4.0  # docs/recipe.md#air-time-weight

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
  empirical_normalization: true  # docs/recipe.md#observation-normalization
  num_threads: 2  # docs/recipe.md#learning-threads
  init_noise_std: 0.5  # docs/recipe.md#initial-std
