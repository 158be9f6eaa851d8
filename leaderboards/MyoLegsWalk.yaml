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
- schema_version: 2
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
  notes: 'reference set (issue 12): paper configuration, Tables A.3/A.4; the weight bound opens at weight_start
    = 1e6 steps, so up to 1e6 steps DynSyn acts through its group actions only'
- schema_version: 2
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
  notes: 'reference set (issue 12): paper configuration, Tables A.3/A.4; play phase = half of the budget
    (Table A.3''s split), protocol.play_steps'
