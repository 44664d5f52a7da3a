# Experiment C (SPEC §5, paper "Scaled Locomotion"): 600 tasks = |v_x*| in [0, 2.5] (5 cells of 0.5)
# x |w_z*| in [0, 3] (6 cells of 0.5) x 5 terrain types (no flat) x 4 terrain levels; |v_y*| uniform
# in [0, 0.5] (one cell); height scan on, [512, 256, 128] networks, 4096 envs, 1500 PPO iterations
# (the paper reports 1500 and 3000). Task id = (((vx * 1 + vy) * 6 + wz) * 5 + terrain) * 4 + level.
# Success of a task (herd eval, stages.csv): > 900 alive steps and EPTE-SP of v_x and w_z < 30%.
#   herd experiment --task exp_c_scaled --methods lp,alp,plr,lrpc,sc,uniform --seeds 1
# Each value that departs from the paper or a default points to its section of docs/recipe.md.
experiment_name: exp_c_scaled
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
  vx: {lo: 0.0, hi: 2.5, cells: 5}
  vy: {lo: 0.0, hi: 0.5, cells: 1}
  wz: {lo: 0.0, hi: 3.0, cells: 6}
  terrain: [stairs_down, stairs_up, slope_up, slope_down, rough]
  terrain_levels: [0, 1, 2, 3]

curriculum:
  method: lp

ppo:
  actor_hidden: [512, 256, 128]
  critic_hidden: [512, 256, 128]
  empirical_normalization: true  # docs/recipe.md#observation-normalization
  num_threads: 2  # docs/recipe.md#learning-threads
  init_noise_std: 0.5  # docs/recipe.md#initial-std
