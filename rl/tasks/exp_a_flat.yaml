# Experiment A (SPEC §5, paper "Multi-Level Linear-Velocity Tracking on Flat Terrain"): flat ground,
# |v_x*| in [0, 4] m/s in 8 tasks of 0.5 m/s, v_y* = w_z* = 0, no height scan, [128, 128, 128]
# networks, 4096 envs, 300 PPO iterations. The curriculum is a config value:
#   herd train --task exp_a_flat curriculum.method=uniform        (lp | alp | plr | lrpc | sc | uniform)
#   herd experiment --task exp_a_flat --methods lp,alp,plr,lrpc,sc,uniform --seeds 3
# SC grows |v_x,max| along the vx dimension: 1 + 3 / (1 + exp(-0.002 (k - 1000))) (reaches 4 m/s only
# near k = 3000, so within 300 iterations SC trains |v_x*| <= 1.59 m/s: the paper's schedule as given).
# Every key not given here keeps its default (the config schema in rl/runner/, rl/locomotion.h,
# rl/ppo/config.h, curriculum/curriculum.h: beta 1, floor 0.1, stage_length 5, ema 0.5, carry); the
# reward weights not given are rl/locomotion.h's (the paper's, with docs/recipe.md#joint-acceleration
# and docs/recipe.md#action-rate). Each value that departs from the paper or a default points to its
# section of docs/recipe.md.
experiment_name: exp_a_flat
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
  penalty_scale_start: 0.005  # docs/recipe.md#cost-curriculum
  penalty_scale_rate: 0.99  # docs/recipe.md#cost-curriculum
  curriculum_signal: tracking  # docs/recipe.md#curriculum-signal
  foot_clearance_swing: true  # docs/recipe.md#foot-clearance
  foot_clearance_std: 0.005  # docs/recipe.md#foot-clearance
  rewards:
    flat_orientation_l2: 5.0  # docs/recipe.md#flat-orientation
    feet_air_time: 4.0  # docs/recipe.md#air-time-weight
    foot_clearance: 1.5  # docs/recipe.md#foot-clearance

tasks:
  vx: {lo: 0.0, hi: 4.0, cells: 8}
  vy: {lo: 0.0, hi: 0.0, cells: 1}
  wz: {lo: 0.0, hi: 0.0, cells: 1}
  terrain: [flat]

curriculum:
  method: lp
  beta: 0.5  # docs/recipe.md#curriculum-signal

ppo:
  actor_hidden: [128, 128, 128]
  critic_hidden: [128, 128, 128]
  empirical_normalization: true  # docs/recipe.md#observation-normalization
  num_threads: 2  # docs/recipe.md#learning-threads
  init_noise_std: 0.5  # docs/recipe.md#initial-std
