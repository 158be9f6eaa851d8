schema_version: 3
agent: sac
agent_config_hash: a8a5d2b8c71f
agent_config:
  learning_rate: 0.001
  learning_rate_schedule: linear
  batch_size: 256
  buffer_size: 3000000
  learning_starts: 100
  gamma: 0.98
  tau: 0.02
  train_freq: 1
  gradient_steps: 4
  target_update_interval: 1
  n_envs: 80
  ent_coef: auto
  target_entropy: auto
  net_arch: [256, 256]
  activation: relu
  total_timesteps: 500000
  normalize_observation: true
  clip_observation: 10.0
  normalize_reward: false
  n_workers: null
  checkpoint_interval: 100000
  checkpoint_keep: 2
  device: cpu
  overlap: true
  precision: auto
  torch_threads: 1
  env_options: {start: stand}
env: musclebench/MyoLegsWalk-v0
env_config:
  body: myolegs
  terrain: flat
  target_forward_velocity: 1.2
  target_lateral_velocity: 0.0
  min_height: 0.8
  min_height_above_feet: 0.61
  max_rotation: 0.8
  hip_period: 100
  hip_amplitude: 0.8
  velocity_kernel: gaussian
  start: stand
  stride_frame: null
  reset_noise_scale: null
  initial_forward_velocity: 0.0
  hill_height: 0.63
  rough_range: [-0.02, 0.06]
  velocity_weight: 5.0
  cyclic_hip_weight: 10.0
  reference_rotation_weight: 10.0
  joint_angle_weight: 5.0
  action_regularization_weight: 1.0
  done_weight: 100.0
  max_episode_steps: 1000
musclebench_version: 0.1.0
git_commit: 5e6ef9b0c93909e698dfaa5448ae3108b87a38cb
git_dirty: false
steps: 500000
seeds: [0]
final_returns: [1060.480679016556]
mean: 1060.480679016556
std: 0.0
curve:
- step: 0
  mean: 79.21074240005213
  std: 0.0
  per_seed: [79.21074240005213]
  metrics:
    forward_velocity: [-0.2125145546814029]
    distance: [-0.11471072216988121]
    fall_rate: [1.0]
- step: 50000
  mean: -65.43637113171981
  std: 0.0
  per_seed: [-65.43637113171981]
  metrics:
    forward_velocity: [-0.21957850523400255]
    distance: [-0.1141412053381324]
    fall_rate: [1.0]
- step: 100000
  mean: 205.40628938699632
  std: 0.0
  per_seed: [205.40628938699632]
  metrics:
    forward_velocity: [-0.5526019464614798]
    distance: [-0.4447115645775468]
    fall_rate: [1.0]
- step: 150000
  mean: 722.0220408574144
  std: 0.0
  per_seed: [722.0220408574144]
  metrics:
    forward_velocity: [0.28633785377362725]
    distance: [0.44195070271179054]
    fall_rate: [1.0]
- step: 200000
  mean: 263.4724595943931
  std: 0.0
  per_seed: [263.4724595943931]
  metrics:
    forward_velocity: [0.3027885644273141]
    distance: [0.3403251696685529]
    fall_rate: [1.0]
- step: 250000
  mean: 541.0596661577664
  std: 0.0
  per_seed: [541.0596661577664]
  metrics:
    forward_velocity: [0.04508491401004]
    distance: [0.07536228787918714]
    fall_rate: [0.6]
- step: 300000
  mean: 489.94165400054453
  std: 0.0
  per_seed: [489.94165400054453]
  metrics:
    forward_velocity: [-0.36174606982615676]
    distance: [-0.38522214176329667]
    fall_rate: [1.0]
- step: 350000
  mean: 1304.669066734888
  std: 0.0
  per_seed: [1304.669066734888]
  metrics:
    forward_velocity: [0.4162579574765461]
    distance: [0.6927636092090327]
    fall_rate: [1.0]
- step: 400000
  mean: 1138.1797632450016
  std: 0.0
  per_seed: [1138.1797632450016]
  metrics:
    forward_velocity: [0.6131265967592524]
    distance: [0.8379517525521998]
    fall_rate: [0.8]
- step: 450000
  mean: 1175.757722178796
  std: 0.0
  per_seed: [1175.757722178796]
  metrics:
    forward_velocity: [0.49127532104169563]
    distance: [0.7082539485310994]
    fall_rate: [1.0]
- step: 500000
  mean: 1060.480679016556
  std: 0.0
  per_seed: [1060.480679016556]
  metrics:
    forward_velocity: [0.2740055402737357]
    distance: [0.4055231180740642]
    fall_rate: [1.0]
protocol:
  eval_every: 50000
  eval_episodes: 5
  eval_seeds: [10000, 10001, 10002, 10003, 10004]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [500000]
  precision: bf16
  overlap: true
  sampler_workers: 1
steps_per_second: 979.591814438704
wall_seconds: 531.6780158099991
hardware:
  node: vm
  platform: Linux-6.18.44-fc-v3296-x86_64-with-glibc2.36
  python: 3.11.7
  cpu: AMD EPYC
  logical_cores: 2
  memory_gib: 23.5
  torch: 2.13.0+cpu
  torch_threads: 1
  gpu: null
  cpu_arch: x86_64
  cpu_bf16_native: true
  cpu_bf16_flags: [avx512_bf16]
  torch_cpu_capability: AVX512
date: '2026-12-20T18:28:21+00:00'
assets:
  model: myolegs
  mujoco_version: 4.0.1
  myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
  env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
  env_config_sha256: 10675f2e23f1b589bead50b9c06f0f5b2635033554734a2597af5cc2e5507056
task_metrics:
  forward_velocity:
    mean: 0.2740055402737357
    std: 0.0
    per_seed: [0.2740055402737357]
  distance:
    mean: 0.4055231180740642
    std: 0.0
    per_seed: [0.4055231180740642]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0]
