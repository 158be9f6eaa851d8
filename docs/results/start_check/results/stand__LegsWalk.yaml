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
env: musclebench/LegsWalk-v0
env_config:
  body: legs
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
  action_regularization_weight: 0.0
  done_weight: 100.0
  max_episode_steps: 1000
musclebench_version: 0.1.0
git_commit: 5e6ef9b0c93909e698dfaa5448ae3108b87a38cb
git_dirty: false
steps: 500000
seeds: [0]
final_returns: [1201.9724395282694]
mean: 1201.9724395282694
std: 0.0
curve:
- step: 0
  mean: 261.79013261325406
  std: 0.0
  per_seed: [261.79013261325406]
  metrics:
    forward_velocity: [-0.5073956572924472]
    distance: [-0.4593529092207819]
    fall_rate: [1.0]
- step: 50000
  mean: 68.21840677295206
  std: 0.0
  per_seed: [68.21840677295206]
  metrics:
    forward_velocity: [-0.5354387213541438]
    distance: [-0.4333867795665401]
    fall_rate: [1.0]
- step: 100000
  mean: 250.97296448943553
  std: 0.0
  per_seed: [250.97296448943553]
  metrics:
    forward_velocity: [-0.6113564252269439]
    distance: [-0.48144215491509035]
    fall_rate: [1.0]
- step: 150000
  mean: -60.892242585841814
  std: 0.0
  per_seed: [-60.892242585841814]
  metrics:
    forward_velocity: [-0.5156768458220097]
    distance: [-0.4814224824977604]
    fall_rate: [1.0]
- step: 200000
  mean: 322.50964234234164
  std: 0.0
  per_seed: [322.50964234234164]
  metrics:
    forward_velocity: [-0.5304795021809601]
    distance: [-0.42504611456899405]
    fall_rate: [1.0]
- step: 250000
  mean: 298.4629987212061
  std: 0.0
  per_seed: [298.4629987212061]
  metrics:
    forward_velocity: [-0.5211807310744975]
    distance: [-0.44829777014492295]
    fall_rate: [1.0]
- step: 300000
  mean: 727.136593899507
  std: 0.0
  per_seed: [727.136593899507]
  metrics:
    forward_velocity: [0.4516685577742049]
    distance: [0.57653468216218]
    fall_rate: [1.0]
- step: 350000
  mean: 606.1707306172062
  std: 0.0
  per_seed: [606.1707306172062]
  metrics:
    forward_velocity: [-0.41588348883526693]
    distance: [-0.4454187441520971]
    fall_rate: [1.0]
- step: 400000
  mean: 1226.1635825026503
  std: 0.0
  per_seed: [1226.1635825026503]
  metrics:
    forward_velocity: [0.4192579947979279]
    distance: [0.7148929836680258]
    fall_rate: [0.8]
- step: 450000
  mean: 789.3212885122637
  std: 0.0
  per_seed: [789.3212885122637]
  metrics:
    forward_velocity: [0.4561040470575871]
    distance: [0.5027897976360701]
    fall_rate: [1.0]
- step: 500000
  mean: 1201.9724395282694
  std: 0.0
  per_seed: [1201.9724395282694]
  metrics:
    forward_velocity: [0.46806058156643104]
    distance: [0.7256033900921217]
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
steps_per_second: 275.562265524439
wall_seconds: 1853.240234623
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
date: '2026-12-20T18:01:48+00:00'
assets:
  model: legs
  mujoco_version: 4.0.1
  ms_human_700: {source: musclebench.assets, files: 237, tree_sha256: 720926d340e3c53a4c1ef53834c97123f2dda7702ab860a1e08f5927618d2718,
    verified: false}
  env_model_sha256: 67592336587c3f315b312051e85806f6cfec5d1befc76f77e2e05ad4ec0af50b
  env_config_sha256: 1b0d18d662fe799d425488dc8a994f73e3075db7178f7216f1fd6888c7bf9bdb
task_metrics:
  forward_velocity:
    mean: 0.46806058156643104
    std: 0.0
    per_seed: [0.46806058156643104]
  distance:
    mean: 0.7256033900921217
    std: 0.0
    per_seed: [0.7256033900921217]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0]
