env: musclebench/MyoLegsWalk-v0
entries:
- schema_version: 1
  agent: sac
  agent_config_hash: 5257286e69c1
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 3000000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: 928bb8eb55d4c834ff3ae4c9e3793661d807db76
  git_dirty: true
  steps: 2000
  seeds: [0, 1]
  final_returns: [-48.18015468859417, -8.08032199573082]
  mean: -28.130238342162496
  std: 20.049916346431676
  curve:
  - {step: 0, mean: 81.26881170858441, std: 2.312951883779803}
  - {step: 1000, mean: -32.63833728583056, std: 13.120007365142811}
  - {step: 2000, mean: -28.130238342162496, std: 20.049916346431676}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 22.22229937412964
  wall_seconds: 225.14613536699972
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T14:27:01+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
- schema_version: 1
  agent: dynsyn
  agent_config_hash: 8ffe4360d75a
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 3000000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
    weight_start: 1000000
    weight_rate: 5.0e-08
    weight_scale: 0.1
    weight_log_std: 0.5
    groups: null
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: 928bb8eb55d4c834ff3ae4c9e3793661d807db76
  git_dirty: true
  steps: 2000
  seeds: [0, 1]
  final_returns: [-137.4709116562059, -181.19988109281257]
  mean: -159.33539637450923
  std: 21.86448471830333
  curve:
  - {step: 0, mean: 81.9517950091344, std: 1.314050775354218}
  - {step: 1000, mean: -62.08352028004239, std: 28.278439546412784}
  - {step: 2000, mean: -159.33539637450923, std: 21.86448471830333}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 25.010283624228475
  wall_seconds: 192.73962982299963
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T14:30:52+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
- schema_version: 1
  agent: sar
  agent_config_hash: 1fe9f7860068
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
    n_envs: 4
    ent_coef: auto
    target_entropy: auto
    net_arch: [256, 256]
    activation: relu
    total_timesteps: 1500000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
    play_timesteps: 1500000
    synergy_dim: 20
    blend_weight: 0.66
    preview_episodes: 100
    return_percentile: 80
    collection_episodes: 2000
    synergy_path: null
  env: musclebench/MyoLegsWalk-v0
  musclebench_version: 0.1.0
  git_commit: 97594023dce633cc983ec27071bf0bed4c9369b9
  git_dirty: true
  steps: 2000
  seeds: [0, 1]
  final_returns: [-182.63231389460844, -111.67672350758797]
  mean: -147.1545187010982
  std: 35.47779519351024
  curve:
  - {step: 0, mean: 81.26881170858441, std: 2.312951883779803}
  - {step: 1000, mean: -71.00337255101007, std: 12.87602594407262}
  - {step: 2000, mean: -147.1545187010982, std: 35.47779519351024}
  protocol:
    eval_every: 1000
    eval_episodes: 2
    eval_seeds: [10000, 10001]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [2000, 2000]
  steps_per_second: 25.674087597156237
  wall_seconds: 190.8458382140002
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T14:37:18+00:00'
  assets:
    model: myolegs
    mujoco_version: 4.0.1
    myolegs: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 5c3663c86568fb0d7e8e11778a56f8e44664dca40bc0e1cdd1ee8e34b2c5316a}
    env_model_sha256: 81583c3f80d71c1a5158bf69f12150a028561d3872877d581aeaa10ab67da04a
