schema_version: 3
agent: sac
agent_config_hash: 77f799371ea4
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
  env_options: {}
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
  start: stride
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
final_returns: [507.4349872401637]
mean: 507.4349872401637
std: 0.0
curve:
- step: 0
  mean: 164.9637962684447
  std: 0.0
  per_seed: [164.9637962684447]
  metrics:
    forward_velocity: [1.661313257823607]
    distance: [0.39541890675475483]
    fall_rate: [1.0]
- step: 50000
  mean: 124.05215993818395
  std: 0.0
  per_seed: [124.05215993818395]
  metrics:
    forward_velocity: [1.8221825618745342]
    distance: [0.5978441958974656]
    fall_rate: [1.0]
- step: 100000
  mean: 64.56958277545705
  std: 0.0
  per_seed: [64.56958277545705]
  metrics:
    forward_velocity: [1.3990207539369999]
    distance: [0.9933600434264156]
    fall_rate: [1.0]
- step: 150000
  mean: 268.34571019554795
  std: 0.0
  per_seed: [268.34571019554795]
  metrics:
    forward_velocity: [1.5492692630439988]
    distance: [0.9714961886018078]
    fall_rate: [1.0]
- step: 200000
  mean: 317.4720963374698
  std: 0.0
  per_seed: [317.4720963374698]
  metrics:
    forward_velocity: [1.795424720856857]
    distance: [1.0376410660261985]
    fall_rate: [1.0]
- step: 250000
  mean: 406.68521439964036
  std: 0.0
  per_seed: [406.68521439964036]
  metrics:
    forward_velocity: [1.644627980802838]
    distance: [0.9334701633482038]
    fall_rate: [1.0]
- step: 300000
  mean: 502.4201680652268
  std: 0.0
  per_seed: [502.4201680652268]
  metrics:
    forward_velocity: [1.4579946188038682]
    distance: [0.7994302227850549]
    fall_rate: [1.0]
- step: 350000
  mean: 470.8637451912409
  std: 0.0
  per_seed: [470.8637451912409]
  metrics:
    forward_velocity: [1.5742069130873322]
    distance: [1.0357753129484801]
    fall_rate: [0.0]
- step: 400000
  mean: 537.3763544618201
  std: 0.0
  per_seed: [537.3763544618201]
  metrics:
    forward_velocity: [1.5074062672120134]
    distance: [1.1271334169717593]
    fall_rate: [1.0]
- step: 450000
  mean: 405.2758010570194
  std: 0.0
  per_seed: [405.2758010570194]
  metrics:
    forward_velocity: [1.6295559462298517]
    distance: [1.0879948645250435]
    fall_rate: [1.0]
- step: 500000
  mean: 507.4349872401637
  std: 0.0
  per_seed: [507.4349872401637]
  metrics:
    forward_velocity: [1.5222774329934563]
    distance: [1.1380902884905446]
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
steps_per_second: 490.6379273833845
wall_seconds: 1050.0165024379994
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
date: '2026-12-20T18:19:24+00:00'
assets:
  model: myolegs
  mujoco_version: 4.0.1
  myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
  env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
  env_config_sha256: 23c59203e96c21d866c93e2ea9aa27895297f48935ae2b14cbf3b13dfb5e98bc
task_metrics:
  forward_velocity:
    mean: 1.5222774329934563
    std: 0.0
    per_seed: [1.5222774329934563]
  distance:
    mean: 1.1380902884905446
    std: 0.0
    per_seed: [1.1380902884905446]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0]
