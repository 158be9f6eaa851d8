env: musclebench/MyoLegsWalk-v0
entries:
- schema_version: 2
  agent: sac
  agent_config_hash: d11e9a064589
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
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: 8000edd8a0d6327d5ab90b95cc1863a5aec5ffb3
  git_dirty: false
  steps: 1000000
  seeds: [0, 1, 2]
  final_returns: [1365.0848909795775, 1933.2077105322765, 1629.1858124275288]
  mean: 1642.4928046464609
  std: 232.1259594208328
  curve:
  - step: 0
    mean: 84.06749002390157
    std: 4.448125757455464
    per_seed: [79.21074192428253, 83.03353356466907, 89.95819458275312]
    metrics:
      distance: [-0.1147107217217056, -0.14647380317895026, -0.10317548725909112]
      fall_rate: [1.0, 1.0, 1.0]
      forward_velocity: [-0.2125145538622663, -0.2570076985401066, -0.19473694761915913]
  - step: 100000
    mean: 23.42604447269758
    std: 74.35633398147374
    per_seed: [125.88278815336521, -48.3025312815533, -7.302123453719171]
    metrics:
      distance: [-0.08414246612630619, -0.22576597753379096, -0.18752532320438547]
      fall_rate: [0.0, 0.6, 0.0]
      forward_velocity: [-0.20416919336567735, -0.20491385494483444, -0.2678062668161062]
  - step: 200000
    mean: 534.3289343917987
    std: 230.0163964312136
    per_seed: [311.23186494298915, 850.8947541029007, 440.86018412950654]
    metrics:
      distance: [0.19859109901386215, -0.1688613278494755, -0.2641436153202011]
      fall_rate: [1.0, 1.0, 1.0]
      forward_velocity: [0.20915164096138486, -0.11519847222833879, -0.304001779611323]
  - step: 300000
    mean: 666.4500678777475
    std: 165.48144436876004
    per_seed: [798.5797350562581, 767.6648682372445, 433.1056003397399]
    metrics:
      distance: [0.6250400603059438, 0.7506414589432391, -0.16041557856337127]
      fall_rate: [0.8, 1.0, 1.0]
      forward_velocity: [0.46511801566625427, 0.5504955159285514, -0.15565284883033112]
  - step: 400000
    mean: 1009.9317523437567
    std: 264.99085173738797
    per_seed: [644.0742626630001, 1263.1559464687855, 1122.5650478994842]
    metrics:
      forward_velocity: [0.050000136072052545, 0.4774837473712427, 0.45599077897986867]
      distance: [0.0863493427645685, 0.770988399833165, 0.639811831959411]
      fall_rate: [1.0, 0.8, 1.0]
  - step: 500000
    mean: 891.0500394901497
    std: 220.59828887248253
    per_seed: [658.1922065126645, 827.6781500964578, 1187.2797618613274]
    metrics:
      forward_velocity: [-0.15686806334334893, -0.265061489535178, -0.10308824185977998]
      distance: [-0.17889405500367608, -0.34186332382301393, -0.20289097604860765]
      fall_rate: [1.0, 1.0, 1.0]
  - step: 600000
    mean: 1470.8203024604427
    std: 83.22197124949587
    per_seed: [1423.835656125258, 1400.8611569154134, 1587.7640943406566]
    metrics:
      forward_velocity: [0.39603018038912013, 0.5331437956579231, 0.24863366464819053]
      distance: [0.6936961054719466, 0.7582126382688402, 0.5057380993289043]
      fall_rate: [1.0, 1.0, 1.0]
  - step: 700000
    mean: 1457.7612287750992
    std: 93.25789366226164
    per_seed: [1423.9871095382264, 1364.2398025429786, 1585.0567742440928]
    metrics:
      forward_velocity: [0.13773514310933152, 0.5540095025256524, 0.30739613169313296]
      distance: [0.26546740505939675, 0.8480717320276236, 0.5798368949676427]
      fall_rate: [1.0, 1.0, 1.0]
  - step: 800000
    mean: 1343.2530039082
    std: 150.87676574746976
    per_seed: [1340.1488115642169, 1529.5710889851955, 1160.039111175188]
    metrics:
      forward_velocity: [0.33357378149857964, 0.3997203345470145, 0.4132929875128283]
      distance: [0.6117583841893155, 0.6759150612994664, 0.6722416495826474]
      fall_rate: [1.0, 1.0, 1.0]
  - step: 900000
    mean: 1694.8363483348355
    std: 311.0872340410783
    per_seed: [1645.6048623130305, 2098.0615159023073, 1340.8426667891686]
    metrics:
      forward_velocity: [-0.19550617186495406, 0.2949106530509396, 0.5029199221670546]
      distance: [-0.3936426052088368, 0.6810784163855772, 0.7758091785473743]
      fall_rate: [1.0, 1.0, 1.0]
  - step: 1000000
    mean: 1642.4928046464609
    std: 232.1259594208328
    per_seed: [1365.0848909795775, 1933.2077105322765, 1629.1858124275288]
    metrics:
      forward_velocity: [0.38822837531492915, 0.359850453215356, 0.4133379229495384]
      distance: [0.6759572895397365, 0.8457920107449585, 0.7475120944444829]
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
  steps_per_second: 624.8905648933911
  wall_seconds: 4993.012343953003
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
  date: '2026-12-16T08:24:18+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: e4afb1b2ac1608c167bdf95d54da2f1411542c2574f5e0b198afe2c509530878}
    env_model_sha256: 7038deeb0203c0d87e79ea81181cd07de0f35e02622e5b88d5fd753ccd32f193
  task_metrics:
    forward_velocity:
      mean: 0.38713891715994125
      std: 0.02184975276663898
      per_seed: [0.38822837531492915, 0.359850453215356, 0.4133379229495384]
    distance:
      mean: 0.756420464909726
      std: 0.06962029124698908
      per_seed: [0.6759572895397365, 0.8457920107449585, 0.7475120944444829]
    fall_rate:
      mean: 1.0
      std: 0.0
      per_seed: [1.0, 1.0, 1.0]
  notes: 'reference set (issue 12): paper configuration, Tables A.3/A.4'
