schema_version: 3
agent: deprl
agent_config_hash: 1a263339ce73
agent_config:
  activation: relu
  batch_size: 256
  buffer_size: 3000000
  checkpoint_interval: 100000
  checkpoint_keep: 2
  clip_observation: 10.0
  dep_bias_rate: 0.002
  dep_buffer_size: 200
  dep_kappa: 1169.7
  dep_normalization: independent
  dep_q_norm: l2
  dep_regularization: 32
  dep_s4avg: 2
  dep_sensor_delay: 1
  dep_sensors: muscle_length
  dep_tau: 40
  dep_time_dist: 5
  dep_warmup_steps: 200000
  dep_with_learning: true
  device: cpu
  ent_coef: 0.2
  env_options: {}
  gamma: 0.98
  gradient_steps: 4
  intervention_length: 5
  intervention_proba: 0.0004
  learning_rate: 0.0003
  learning_rate_schedule: constant
  learning_starts: 100
  n_envs: 80
  n_step: 2
  n_workers: null
  net_arch: [256, 256]
  normalize_observation: true
  normalize_reward: false
  overlap: true
  precision: auto
  target_entropy: auto
  target_update_interval: 1
  tau: 0.02
  test_episode_every: 3
  torch_threads: 1
  total_timesteps: 1000000
  train_freq: 1
env: musclebench/MyoHandReorient100-v0
env_config:
  action_regularization_weight: 5.0
  bonus_cosine_thresholds: [0.9, 0.95]
  bonus_high_factor: 5.0
  bonus_position_threshold: 0.075
  bonus_weight: 10.0
  drop_threshold: 0.075
  drop_weight: 5.0
  max_episode_steps: 50
  muscle_force_scale: 0.001
  orientation_weight: 1.0
  position_weight: 1.0
  target_euler_high: [1.0, 1.2, 0.0]
  target_euler_low: [-1.0, -0.8, 0.0]
musclebench_version: 0.1.0
git_commit: d1e8f08ac3f4b57b0e3dd3c0fc630119ee73a3cd
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [283.50238006343614, 622.968769000341, 524.322702509212]
mean: 476.9312838576631
std: 142.58054384760982
curve:
- step: 0
  mean: 222.44359940730283
  std: 9.115735932053697
  per_seed: [228.6585626491436, 209.55472543655165, 229.11751013621324]
  metrics:
    drop_rate: [0.2, 0.2, 0.2]
    success_rate: [0.0, 0.0, 0.0]
- step: 50000
  mean: 192.32211418679324
  std: 10.232630869581774
  per_seed: [205.84321530653793, 190.02754281987586, 181.095584433966]
  metrics:
    drop_rate: [0.6, 0.6, 0.7]
    success_rate: [0.0, 0.0, 0.0]
- step: 100000
  mean: 192.27916463116776
  std: 10.302944406188315
  per_seed: [206.35998468187668, 188.48280688347108, 181.9947023281556]
  metrics:
    drop_rate: [0.5, 0.7, 0.7]
    success_rate: [0.0, 0.0, 0.0]
- step: 150000
  mean: 191.7968542807046
  std: 10.7957670899039
  per_seed: [206.36546897382578, 188.46722518043765, 180.55786868785034]
  metrics:
    drop_rate: [0.5, 0.7, 0.8]
    success_rate: [0.0, 0.0, 0.0]
- step: 200000
  mean: 192.1179807938379
  std: 10.694656636904496
  per_seed: [206.33026763752144, 189.49198222195054, 180.53169252204174]
  metrics:
    drop_rate: [0.5, 0.7, 0.8]
    success_rate: [0.0, 0.0, 0.0]
- step: 250000
  mean: 344.95711138999724
  std: 173.02809566698693
  per_seed: [161.88571320113024, 295.8808258988487, 577.1047950700128]
  metrics:
    drop_rate: [0.3, 0.2, 0.2]
    success_rate: [0.0, 0.1, 0.2]
- step: 300000
  mean: 333.55030554708304
  std: 85.52805198265172
  per_seed: [439.47942361098285, 331.1509319056175, 230.02056112464888]
  metrics:
    drop_rate: [0.2, 0.1, 0.1]
    success_rate: [0.2, 0.1, 0.1]
- step: 350000
  mean: 431.1531658085407
  std: 25.471336522839675
  per_seed: [435.9477591575818, 459.6741870435155, 397.8375512245249]
  metrics:
    drop_rate: [0.2, 0.2, 0.2]
    success_rate: [0.3, 0.2, 0.0]
- step: 400000
  mean: 391.2038825733667
  std: 160.645959544668
  per_seed: [505.72407493397077, 503.86885997936133, 164.018712806768]
  metrics:
    drop_rate: [0.2, 0.1, 0.3]
    success_rate: [0.2, 0.3, 0.1]
- step: 450000
  mean: 488.106310487268
  std: 77.97378938699136
  per_seed: [528.984233203194, 556.3612853531158, 378.97341290549423]
  metrics:
    drop_rate: [0.1, 0.2, 0.3]
    success_rate: [0.2, 0.3, 0.2]
- step: 500000
  mean: 559.0912437766991
  std: 86.36933608409637
  per_seed: [449.76922885874535, 566.5715760166797, 660.9329264546723]
  metrics:
    drop_rate: [0.2, 0.2, 0.3]
    success_rate: [0.2, 0.3, 0.2]
- step: 550000
  mean: 435.87806821333606
  std: 25.59785351375648
  per_seed: [471.83398591481966, 414.2594853157164, 421.54073340947207]
  metrics:
    drop_rate: [0.2, 0.2, 0.3]
    success_rate: [0.3, 0.2, 0.2]
- step: 600000
  mean: 605.5467167560514
  std: 83.71536422075302
  per_seed: [491.4131359398566, 689.8630504167401, 635.3639639115578]
  metrics:
    drop_rate: [0.2, 0.1, 0.2]
    success_rate: [0.1, 0.2, 0.2]
- step: 650000
  mean: 526.2498267550396
  std: 57.3063351376979
  per_seed: [594.2951497406132, 530.3506433986057, 454.10368712590025]
  metrics:
    drop_rate: [0.2, 0.3, 0.4]
    success_rate: [0.2, 0.2, 0.2]
- step: 700000
  mean: 536.681247768393
  std: 67.6437547396813
  per_seed: [468.80927224043916, 512.2343396092241, 629.0001314555155]
  metrics:
    drop_rate: [0.1, 0.1, 0.3]
    success_rate: [0.2, 0.3, 0.2]
- step: 750000
  mean: 408.94638044516023
  std: 94.53131665398578
  per_seed: [325.9343833407998, 541.2048500108806, 359.6999079838004]
  metrics:
    drop_rate: [0.1, 0.1, 0.1]
    success_rate: [0.1, 0.3, 0.1]
- step: 800000
  mean: 625.4986913086819
  std: 77.43538916163729
  per_seed: [675.4988628166657, 516.1223862817192, 684.8748248276612]
  metrics:
    drop_rate: [0.2, 0.2, 0.1]
    success_rate: [0.3, 0.3, 0.3]
- step: 850000
  mean: 647.3138782979246
  std: 104.883460562179
  per_seed: [631.2958990713735, 783.0271305862203, 527.6186052361799]
  metrics:
    drop_rate: [0.0, 0.1, 0.1]
    success_rate: [0.2, 0.3, 0.1]
- step: 900000
  mean: 704.8168961310299
  std: 64.17690842916052
  per_seed: [790.6309098825429, 636.3173191190281, 687.502459391519]
  metrics:
    drop_rate: [0.1, 0.1, 0.2]
    success_rate: [0.3, 0.3, 0.3]
- step: 950000
  mean: 529.0033824900676
  std: 132.97597575439264
  per_seed: [411.2251955342452, 460.9273658006624, 714.8575861352949]
  metrics:
    drop_rate: [0.2, 0.1, 0.2]
    success_rate: [0.3, 0.3, 0.2]
- step: 1000000
  mean: 476.9312838576631
  std: 142.58054384760982
  per_seed: [283.50238006343614, 622.968769000341, 524.322702509212]
  metrics:
    drop_rate: [0.2, 0.1, 0.3]
    success_rate: [0.1, 0.1, 0.2]
protocol:
  eval_every: 50000
  eval_episodes: 10
  eval_seeds: [10000, 10001, 10002, 10003, 10004, 10005, 10006, 10007, 10008, 10009]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [1000000, 1000000, 1000000]
  overlap: true
  precision: fp32
  sampler_workers: 2
  resumed_at:
  - []
  - []
  - [150000]
  resumed_exactly:
  - []
  - []
  - [true]
steps_per_second: 862.5745924176566
wall_seconds: 3647.439531139001
hardware:
  cpu: AMD EPYC
  cpu_arch: x86_64
  cpu_bf16_flags: []
  cpu_bf16_native: false
  gpu: null
  logical_cores: 2
  memory_gib: 23.5
  node: vm
  platform: Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36
  python: 3.11.7
  torch: 2.13.0+cpu
  torch_cpu_capability: AVX2
  torch_threads: 1
date: '2026-12-24T10:41:33+00:00'
assets:
  model: myohand
  mujoco_version: 4.0.1
  myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: bbf1fbdeb19ef5f74132c3029c22c6b799e7c41acadccfd5f545646dfc14a075}
  env_model_sha256: 4f9df9278dfeb06adc880a1b664443800f4fc593d6cd43c5ea34b29a1824d03d
  env_config_sha256: e2b431dc418d8048c32c955d18a4653dff9c564d88e1ff9ebeaf4b6ad709f9d4
task_metrics:
  drop_rate:
    mean: 0.20000000000000004
    std: 0.0816496580927726
    per_seed: [0.2, 0.1, 0.3]
  success_rate:
    mean: 0.13333333333333333
    std: 0.047140452079103175
    per_seed: [0.1, 0.1, 0.2]
notes: 'reference set at the paper''s budgets: paper configuration, Tables A.3/A.4'
