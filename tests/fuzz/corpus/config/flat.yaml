# Experiment A (SPEC §5): flat ground, |v_x*| in [0, 4] m/s in 8 tasks of 0.5 m/s, v_y* = w_z* = 0,
# no height scan, [128, 128, 128] networks, 4096 envs, 300 PPO iterations, uniform task sampling.
# Every key not given here keeps its default (the config schema in rl/runner/, rl/locomotion.h,
# rl/ppo/config.h, curriculum/curriculum.h); `herd train` writes the resolved config into the run.
# Each value that departs from the paper or a default points to its section of docs/recipe.md.
experiment_name: flat
seed: 1
num_envs: 4096
max_iterations: 300
save_interval: 50

env:
  episode_length_s: 20.0
  decimation: 4
  action_scale: 0.5
  height_scan: false
  kp: 300.0  # docs/recipe.md#stiff-gains
  kd: 5.0  # docs/recipe.md#stiff-gains
  # the paper's weights (SPEC §4), each term times the policy dt 0.02
  rewards:
    track_lin_vel_xy_exp: 1.0
    track_ang_vel_z_exp: 0.5
    lin_vel_z_l2: 4.0
    ang_vel_xy_l2: 0.05
    dof_acc_l2: 2.5e-7  # docs/recipe.md#joint-acceleration
    dof_vel_l2: 0.001
    dof_torques_l2: 0.00002
    action_rate_l2: 0.01  # docs/recipe.md#action-rate
    undesired_contacts: 0.001
    feet_air_time: 4.0  # docs/recipe.md#air-time-weight
    flat_orientation_l2: 5.0  # docs/recipe.md#flat-orientation
    foot_clearance: 1.5  # docs/recipe.md#foot-clearance
  penalty_scale_start: 0.005  # docs/recipe.md#cost-curriculum
  penalty_scale_rate: 0.99  # docs/recipe.md#cost-curriculum

tasks:
  vx: {lo: 0.0, hi: 4.0, cells: 8}
  vy: {lo: 0.0, hi: 0.0, cells: 1}
  wz: {lo: 0.0, hi: 0.0, cells: 1}
  terrain: [flat]

curriculum:
  method: uniform

ppo:
  actor_hidden: [128, 128, 128]
  critic_hidden: [128, 128, 128]
  empirical_normalization: true  # docs/recipe.md#observation-normalization
  num_threads: 2  # docs/recipe.md#learning-threads
  init_noise_std: 0.5  # docs/recipe.md#initial-std
