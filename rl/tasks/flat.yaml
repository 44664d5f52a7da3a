# Experiment A (SPEC §5): flat ground, |v_x*| in [0, 4] m/s in 8 tasks of 0.5 m/s, v_y* = w_z* = 0,
# no height scan, [128, 128, 128] networks, 4096 envs, 300 PPO iterations, uniform task sampling.
# Every key not given here keeps its default (tools/support/config.h, rl/locomotion.h,
# rl/ppo/config.h, curriculum/curriculum.h); `herd train` writes the resolved config into the run.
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
  # SPEC §1's stiff gains instead of its default kp 80 / kd 2: at 80 / 2 an open-loop trot keeps every
  # foot on the ground 73-88% of the time and does not move (the stance legs sag under the load of
  # two legs); at 300 / 5 the same trot walks 1 m in 4 s either way (tests/rl/gait_test.cpp), and
  # 4096-env runs at 80 / 2 stood still (EPTE-SP v_x 99.4% at 0.5-1.0 m/s after 50 iterations)
  kp: 300.0
  kd: 5.0
  # the paper's weights (SPEC §4; its table is Rudin et al. 2022's, legged_gym), each term times the
  # policy dt 0.02, except two whose units make them dominate: the paper's "joint motion" 0.001
  # (|qddot|^2 + |qdot|^2) keeps 0.001 on |qdot|^2 but takes legged_gym / IsaacLab's 2.5e-7 on
  # |qddot|^2 (rad/s^2): at 0.001 it alone was -25 per second of episode against +0.01 of tracking
  # (iteration 1, 4096 envs) and episodes got shorter; the action rate takes their 0.01 instead of
  # 0.25 (at 0.25: -0.6 to -1.1 per second against +0.005 to +0.06 of tracking, iterations 5-10,
  # 1024 envs). See rl/locomotion.h (RewardWeights).
  rewards:
    track_lin_vel_xy_exp: 1.0
    track_ang_vel_z_exp: 0.5
    lin_vel_z_l2: 4.0
    ang_vel_xy_l2: 0.05
    dof_acc_l2: 2.5e-7
    dof_vel_l2: 0.001
    dof_torques_l2: 0.00002
    action_rate_l2: 0.01
    undesired_contacts: 0.001
    # twice the paper's 2: under the cost curriculum below the air time weighs 4 k_i (0.02 at the
    # start, 0.57 at iteration 100, 1.97 at 200, 3.08 at 300). With 2 the run walked (EPTE-SP 21-30% at
    # 0.5-1.0 m/s) but the deterministic policy fell in 25% of those episodes (64 per bin), nearly all
    # by stubbing a foot at high friction (survival at 0.5-1.0 m/s: 100% with mu 0.5, 58% with 1.0,
    # 30% with 1.25); with 4 it lifts its feet: survival 94.9% at 0.5-1.0 and 96.9% at 1.0-1.5 m/s
    # (herd eval, 256 episodes per bin; 93.8-98.4% at 0.5-1.0 over five seeds of 64; session 4's run:
    # since PPO's per-thread gradient sums the same recipe gives 93.8% and 96.1%)
    feet_air_time: 4.0
    # tried against this recipe without foot_clearance, on the old solver (17 Dec, session 5;
    # 4096 x 300, herd eval 256 episodes, alive at 0.5-1.0 /
    # 1.0-1.5 m/s; this recipe: 93.8% / 96.1%): air time 6: 84.4 / 98.8% (0-0.5 m/s: 64%);
    # undesired_contacts 1.0 (legged_gym's): 61.7 / 94.9%; ppo.entropy_coef 0.01: 75.4 / 98.4%;
    # feet_slide 0.25 (IsaacLab's, off by default): 81.6 / 100%. The falls at 0.5-1.0 m/s are slow (0.5-1 s)
    # forward-left collapses, the base from 0.58 to 0.36 m while v_x overshoots the command (1.2-1.5
    # against 0.6-1.0 m/s) and the base yaws left; alive by friction (128 episodes each) 100% at mu 0.5,
    # 94.5% at 0.8, 90.6% at 1.0, 88.3% at 1.25
    # legged_gym's ANYmal flat "orientation" term, not in the paper's table
    flat_orientation_l2: 5.0
    # IsaacLab's Spot foot_clearance_reward, not in the paper's table: exp(-sum_f (h_f - 0.1 m)^2
    # tanh(2 |v_xy,f|) / 0.05) rewards moving feet that lift to 0.1 m. Since PGS's sliding diagonal
    # (17 Dec, session 6: sliding feet get their full friction) this recipe without it shuffled and
    # stubbed its feet: herd eval (256 episodes, seed 7; EPTE-SP / alive) 56.3% / 52.3% at 0.5-1.0 and
    # 32.9% / 71.9% at 1.0-1.5 m/s (the same recipe had 17.1% / 93.8% and 10.8% / 96.1% on the old
    # solver). Weight 1.0: 14.7% / 97.3%, 9.3% / 100% (seeds 8, 9 at 0.5-1.0: 97.3%, 94.5%);
    # 1.5: 16.1% / 100%, 7.4% / 99.2% (seeds 8-10: 100% and 97.7-99.2%); 2.0: 28.1% / 99.6% (EPTE-SP
    # over 25%). Tried instead: feet_slide 0.25: 13.7% / 99.2%, 7.1% / 100% but 73.4% alive at 0-0.5;
    # feet_slide 0.25 with clearance 1.0: 17.8% / 95.3% (89.8% at seed 9); rsl_rl's symmetry
    # augmentation (ppo.symmetry.use_data_augmentation, old solver, learning 2x slower): 26.8% / 94.1%
    foot_clearance: 1.5
  # Hwangbo et al. 2019's cost curriculum (rl/locomotion.h): every cost term and the air time times
  # k_i = 0.005^(0.99^i) at PPO iteration i: 0.005 at the start, 0.14 at 100, 0.49 at 200, 0.77 at 300.
  # Without it the costs of the action noise (torques under the stiff gains, roll/pitch rate, joint
  # acceleration, short touchdowns) pull the std from 0.5 to 0.2-0.3 within 60-90 iterations and the
  # policy stands (EPTE-SP 0.90 at 0.5-1.0 m/s after 88 iterations, 4096 envs); with the costs at 0
  # the same run keeps improving (0.64 after 80). With this schedule (and the air time at 2): 0.16 at 0.5-1.0
  # and 1.0-1.5 m/s after 140 iterations (stage log, with the action noise). k_0 = 0.1 (Hwangbo's 0.3
  # is of the same order) still collapsed the std (0.22 at 88); 0.005^(0.9875^i), a faster ramp,
  # walked as well (eval survival 92% / 88% at 0.5-1.0 / 1.0-1.5 m/s).
  penalty_scale_start: 0.005
  penalty_scale_rate: 0.99
  # env.only_positive_rewards (legged_gym's clip at 0) stays off: under these penalties and the
  # initial action noise the clipped episode reward was ~0 (<= 4e-4) on all 8 tasks over the first
  # 10 iterations (exp_a_flat, 512 envs), so PPO and the curricula saw no signal at all

tasks:
  vx: {lo: 0.0, hi: 4.0, cells: 8}
  vy: {lo: 0.0, hi: 0.0, cells: 1}
  wz: {lo: 0.0, hi: 0.0, cells: 1}
  terrain: [flat]

curriculum:
  strategy: uniform

ppo:
  actor_hidden: [128, 128, 128]
  critic_hidden: [128, 128, 128]
  # rsl_rl's EmpiricalNormalization: the raw joint velocities (noise +-1.5 rad/s, no scale, as
  # IsaacLab) otherwise dominate the first layer's input
  empirical_normalization: true
  num_threads: 2
  # rsl_rl's initial std 1.0 made the stiff robot's noise cost more than any tracking could earn:
  # 4096 envs learned to fall (mean episode 19 steps at iteration 32, the adaptive lr down to 3e-5);
  # at 0.5 the episodes last the full 20 s from iteration 1
  init_noise_std: 0.5
