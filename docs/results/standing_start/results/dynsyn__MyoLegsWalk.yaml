schema_version: 2
agent: dynsyn
agent_config_hash: dd34fec551d6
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
  total_timesteps: 1000000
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
  weight_start: 1000000
  weight_rate: 5.0e-08
  weight_scale: 0.1
  weight_log_std: 0.5
  weight_network: shared
  groups: null
  n_groups: null
  groups_seed: null
  generation_steps: null
env: musclebench/MyoLegsWalk-v0
musclebench_version: 0.1.0
git_commit: 8000edd8a0d6327d5ab90b95cc1863a5aec5ffb3
git_dirty: false
steps: 1000000
seeds: [0, 1, 2]
final_returns: [1002.3634945415503, 918.1712256558101, 861.9508549027711]
mean: 927.4951917000438
std: 57.701124192849335
curve:
- step: 0
  mean: 62.572057439569505
  std: 17.404784705437077
  per_seed: [87.10889464477125, 48.61618189292681, 51.99109578101045]
  metrics:
    forward_velocity: [-0.26372836975109476, -0.16740331773075007, -0.2949501919252596]
    distance: [-0.15544474076690218, -0.08361591347030523, -0.17695877134070906]
    fall_rate: [1.0, 1.0, 1.0]
- step: 100000
  mean: 294.83319364753703
  std: 36.77503582686205
  per_seed: [270.97780445723674, 346.7833218897677, 266.7384545956068]
  metrics:
    forward_velocity: [-0.6147011018363936, -0.6348245525999636, -0.6154538160021501]
    distance: [-0.42614135814682597, -0.4517041270587436, -0.5059204417849393]
    fall_rate: [1.0, 1.0, 1.0]
- step: 200000
  mean: 451.55322880875775
  std: 125.7885137780449
  per_seed: [524.018365995208, 556.0179530720259, 274.62336735903955]
  metrics:
    forward_velocity: [-0.6848986739075761, -0.6030986266413904, -0.13308333029694638]
    distance: [-0.5024654801703253, -0.4644001673535628, -0.09449936147110585]
    fall_rate: [1.0, 1.0, 1.0]
- step: 300000
  mean: 413.0906027487611
  std: 135.45609010097738
  per_seed: [386.04830816509366, 590.8495783442587, 262.37392173693104]
  metrics:
    forward_velocity: [-0.3186003624485892, -0.6178913698390669, -0.5364031941085778]
    distance: [-0.3488238258034521, -0.4803381531274538, -0.3372045473775401]
    fall_rate: [1.0, 1.0, 1.0]
- step: 400000
  mean: 300.7865065079547
  std: 47.662598525829445
  per_seed: [327.52391852507765, 341.00341467261654, 233.83218632616985]
  metrics:
    forward_velocity: [-0.48528667192077296, -0.47645162988629286, -0.4601486734320771]
    distance: [-0.32918431769226775, -0.5771612646304498, -0.507821291075209]
    fall_rate: [1.0, 1.0, 1.0]
- step: 500000
  mean: 721.5974764976498
  std: 96.78948499997504
  per_seed: [771.0111571564973, 586.3419015185266, 807.4393708179256]
  metrics:
    forward_velocity: [-0.39326027767073496, -0.6307871603262116, -0.010186517724793936]
    distance: [-0.40179545099117797, -0.6823991050395937, -0.02125719117713008]
    fall_rate: [1.0, 1.0, 1.0]
- step: 600000
  mean: 783.1360903295239
  std: 118.86957175478598
  per_seed: [821.3196646816702, 905.8239689064064, 622.2646374004946]
  metrics:
    forward_velocity: [-0.4457924155955638, -0.6466017271336044, -0.24252666226710096]
    distance: [-0.4390778559498488, -0.8852213352540359, -0.1510120054625482]
    fall_rate: [1.0, 1.0, 1.0]
- step: 700000
  mean: 882.703334943382
  std: 55.56492964626818
  per_seed: [867.417678107895, 823.5932336035269, 957.0990931187241]
  metrics:
    forward_velocity: [-0.4359103406020332, -0.7620051195681066, -0.1537323503043717]
    distance: [-0.48087072801511194, -0.9935632918880437, -0.23818841494236098]
    fall_rate: [1.0, 1.0, 1.0]
- step: 800000
  mean: 962.3465188823526
  std: 57.39550143862051
  per_seed: [992.8167558258999, 881.9574375722444, 1012.2653632489139]
  metrics:
    forward_velocity: [-0.4613036943783445, -0.6889751360612821, 0.17937988806386493]
    distance: [-0.5045665897718072, -0.8859497638114491, 0.3617638197894654]
    fall_rate: [1.0, 1.0, 0.8]
- step: 900000
  mean: 962.2475198411818
  std: 205.30224623001868
  per_seed: [859.1552166765011, 778.7351654472694, 1248.8521773997747]
  metrics:
    forward_velocity: [-0.43454287053118845, -0.593417680645139, 0.23993954203568588]
    distance: [-0.4711025901227576, -0.8277359651290999, 0.4477646314576854]
    fall_rate: [0.8, 1.0, 1.0]
- step: 1000000
  mean: 927.4951917000438
  std: 57.701124192849335
  per_seed: [1002.3634945415503, 918.1712256558101, 861.9508549027711]
  metrics:
    forward_velocity: [-0.462393888988714, -0.665683795196051, 0.24173121442623283]
    distance: [-0.5311556808452043, -0.9093963727781492, 0.37240905200759233]
    fall_rate: [1.0, 1.0, 1.0]
protocol:
  eval_every: 100000
  eval_episodes: 5
  eval_seeds: [10000, 10001, 10002, 10003, 10004]
  deterministic: true
  n_envs: 80
  backend: local
  trained_steps: [1000000, 1000000, 1000000]
  precision: bf16
  overlap: true
  sampler_workers: 1
steps_per_second: 622.0031799923682
wall_seconds: 4945.227545757003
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
date: '2026-12-16T09:46:52+00:00'
assets:
  model: myolegs
  mujoco_version: 4.0.1
  myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
  env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
task_metrics:
  forward_velocity:
    mean: -0.2954488232528441
    std: 0.3888045705768026
    per_seed: [-0.462393888988714, -0.665683795196051, 0.24173121442623283]
  distance:
    mean: -0.35604766720525377
    std: 0.5377443005017878
    per_seed: [-0.5311556808452043, -0.9093963727781492, 0.37240905200759233]
  fall_rate:
    mean: 1.0
    std: 0.0
    per_seed: [1.0, 1.0, 1.0]
notes: 'first reference set: paper configuration, Tables A.3/A.4; the weight bound opens at weight_start
  = 1e6 steps, so up to 1e6 steps DynSyn acts through its group actions only'
