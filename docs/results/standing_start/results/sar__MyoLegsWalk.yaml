schema_version: 2
agent: sar
agent_config_hash: 24afd1f7f8a2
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
  play_timesteps: 500000
  synergy_dim: 20
  blend_weight: 0.66
  preview_episodes: 100
  return_percentile: 80
  collection_episodes: 2000
  synergy_path: null
env: musclebench/MyoLegsWalk-v0
musclebench_version: 0.1.0
git_commit: 8000edd8a0d6327d5ab90b95cc1863a5aec5ffb3
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [945.4354112182775, 946.1840789090569, 1531.7190553103246]
mean: 1141.1128484792196
std: 276.2004667351424
curve:
- step: 0
  mean: 84.06749002390157
  std: 4.448125757455464
  per_seed: [79.21074192428253, 83.03353356466907, 89.95819458275312]
  metrics:
    forward_velocity: [-0.2125145538622663, -0.2570076985401066, -0.19473694761915913]
    distance: [-0.1147107217217056, -0.14647380317895026, -0.10317548725909112]
    fall_rate: [1.0, 1.0, 1.0]
- step: 100000
  mean: -27.27991383008444
  std: 54.227066873670594
  per_seed: [-13.483088794878347, -99.50900740026222, 31.15235470488725]
  metrics:
    forward_velocity: [0.15531262339463317, -0.4345547902986439, -0.11106808370041008]
    distance: [0.1289394052004068, -0.36647983231865544, -0.09374686244250893]
    fall_rate: [1.0, 1.0, 1.0]
- step: 200000
  mean: 449.1892092117302
  std: 251.4314239915217
  per_seed: [304.2982935825552, 802.8491908008039, 240.4201432518317]
  metrics:
    forward_velocity: [-0.20374591886913623, 0.44471748372865694, 0.008638558263505392]
    distance: [-0.2632510898914061, 0.6100984494399581, 0.00821826308696394]
    fall_rate: [1.0, 0.4, 1.0]
- step: 300000
  mean: 659.5454807613391
  std: 426.0419304458654
  per_seed: [723.4871193073071, 1146.4206790042479, 108.72864397246254]
  metrics:
    forward_velocity: [0.17563083508437818, 0.46119513060438405, 0.09366796490571645]
    distance: [0.2644351747384914, 0.6539368744860509, 0.10312338033538829]
    fall_rate: [0.8, 1.0, 1.0]
- step: 400000
  mean: 1002.4703787116954
  std: 547.3877034881433
  per_seed: [1531.7384400008002, 1227.0770213246813, 248.59567480960442]
  metrics:
    forward_velocity: [-0.07781461268317444, 0.5233240484557504, 0.04944232978326409]
    distance: [-0.11690771681981164, 0.7505603935633102, 0.06362818788520674]
    fall_rate: [1.0, 1.0, 1.0]
- step: 500000
  mean: -109.98344487141124
  std: 52.42990373674284
  per_seed: [-69.08729058389427, -76.86874919546888, -183.9942948348706]
  metrics:
    forward_velocity: [-0.5219315440925578, -0.47415976348677463, -0.5314042826822508]
    distance: [-0.32467301363853107, -0.30823898044673725, -0.3795865324301144]
    fall_rate: [1.0, 1.0, 1.0]
- step: 600000
  mean: 85.26477995686619
  std: 104.47953851953449
  per_seed: [220.9391986043282, -33.25082759912199, 68.10596886539238]
  metrics:
    forward_velocity: [-0.5067678271116935, -0.5291305282291348, -0.2361825640244269]
    distance: [-0.38727907983218907, -0.3948355900977968, -0.2188116110304895]
    fall_rate: [1.0, 1.0, 1.0]
- step: 700000
  mean: 574.9790795705222
  std: 359.4391441685406
  per_seed: [121.2060410627497, 603.4663304701954, 1000.2648671786217]
  metrics:
    forward_velocity: [-0.04588931878848262, 0.27534461247104036, 0.17638106347221427]
    distance: [-0.04689636830081766, 0.29240774900171407, 0.27538663644484257]
    fall_rate: [1.0, 1.0, 1.0]
- step: 800000
  mean: 1048.6936580044433
  std: 228.66362560979616
  per_seed: [1120.914380878332, 739.6021508702086, 1285.5644422647892]
  metrics:
    forward_velocity: [-0.26064983620638255, 0.0324654813534936, -0.06375032648655041]
    distance: [-0.40471521226968354, 0.04041297663605549, -0.12714330292728154]
    fall_rate: [1.0, 1.0, 1.0]
- step: 900000
  mean: 1105.1814488497855
  std: 455.3612592024727
  per_seed: [480.5718858305947, 1281.736516133442, 1553.2359445853197]
  metrics:
    forward_velocity: [-0.15831297100551492, 0.20210249124715043, 0.05600800202710112]
    distance: [-0.1671991614208449, 0.39902215879394204, 0.11118303817049136]
    fall_rate: [1.0, 1.0, 1.0]
- step: 1000000
  mean: 1141.1128484792196
  std: 276.2004667351424
  per_seed: [945.4354112182775, 946.1840789090569, 1531.7190553103246]
  metrics:
    forward_velocity: [0.24217246314566232, 0.24676463671840154, 0.1021791163213264]
    distance: [0.3367272949607519, 0.33200342615925715, 0.21384557009063299]
    fall_rate: [1.0, 1.0, 1.0]
protocol:
  eval_every: 100000
  eval_episodes: 5
  eval_seeds: [10000, 10001, 10002, 10003, 10004]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [1000000, 1000000, 1000000]
  play_steps: 500000
  precision: bf16
  overlap: true
  sampler_workers: 1
steps_per_second: 570.1194503996675
wall_seconds: 5513.508944511006
hardware:
  node: vm
  platform: Linux-6.18.44-fc-v2633-x86_64-with-glibc2.36
  python: 3.11.7
  cpu: Intel(R) Xeon(R) Processor
  logical_cores: 2
  memory_gib: 23.5
  torch: 2.13.0+cpu
  torch_threads: 1
  gpu: null
  cpu_arch: x86_64
  cpu_bf16_native: true
  cpu_bf16_flags: [amx_bf16, avx512_bf16]
  torch_cpu_capability: AVX512
date: '2026-12-16T12:52:08+00:00'
assets:
  model: myolegs
  mujoco_version: 4.0.1
  myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
  env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
task_metrics:
  forward_velocity:
    mean: 0.19703873872846342
    std: 0.06710207640577154
    per_seed: [0.24217246314566232, 0.24676463671840154, 0.1021791163213264]
  distance:
    mean: 0.29419209707021404
    std: 0.056846295876828185
    per_seed: [0.3367272949607519, 0.33200342615925715, 0.21384557009063299]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0, 1.0, 1.0]
notes: 'first reference set: paper configuration, Tables A.3/A.4; play phase = half of the budget
  (Table A.3''s split), protocol.play_steps'
