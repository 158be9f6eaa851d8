env: musclebench/MyoHandReorient100-v0
entries:
- schema_version: 1
  agent: dynsyn
  agent_config_hash: 81a26b8b01e7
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
    total_timesteps: 20000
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
  env: musclebench/MyoHandReorient100-v0
  musclebench_version: 0.1.0
  git_commit: 5c741a5fad11c280b279fd46e02037a8b7d02eb4
  git_dirty: false
  steps: 20000
  seeds: [0, 1]
  final_returns: [170.51389373517827, 134.46159165119488]
  mean: 152.4877426931866
  std: 18.026151041991696
  curve:
  - {step: 0, mean: 430.51767044967, std: 50.85337234658846}
  - {step: 2500, mean: 103.46808589133374, std: 50.70158107168235}
  - {step: 5000, mean: 93.20510743942751, std: 34.39557854877469}
  - {step: 7500, mean: 147.69692279663775, std: 54.9558855069793}
  - {step: 10000, mean: 88.15461925666249, std: 10.564144670599134}
  - {step: 12500, mean: 92.81250492549201, std: 17.810444417789327}
  - {step: 15000, mean: 104.02877243004157, std: 1.6901278955900807}
  - {step: 17500, mean: 128.7156537090117, std: 29.392635569948695}
  - {step: 20000, mean: 152.4877426931866, std: 18.026151041991696}
  protocol:
    eval_every: 2500
    eval_episodes: 5
    eval_seeds: [10000, 10001, 10002, 10003, 10004]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [20000, 20000]
  steps_per_second: 43.12059848476197
  wall_seconds: 948.1458117510001
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T15:32:06+00:00'
  assets:
    model: myohand
    mujoco_version: 4.0.1
    myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 77441c4432463efce4c329598a964b8529bad9dfa1e4b27e2106519f22b052b2}
    env_model_sha256: ab5872498480843f74102af34ce3c6f58551054526c70b72bd2257cfe0f1b062
- schema_version: 1
  agent: sac
  agent_config_hash: 3ea8743ed2a7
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
    total_timesteps: 20000
    normalize_observation: true
    clip_observation: 10.0
    normalize_reward: false
    n_workers: null
    checkpoint_interval: 100000
    checkpoint_keep: 2
    device: cpu
    torch_threads: 1
  env: musclebench/MyoHandReorient100-v0
  musclebench_version: 0.1.0
  git_commit: 481fab4af72ac13aa301606ebabbbd71bcb00c7b
  git_dirty: false
  steps: 20000
  seeds: [0, 1]
  final_returns: [63.41726801564649, 133.5037852775839]
  mean: 98.4605266466152
  std: 35.0432586309687
  curve:
  - {step: 0, mean: 357.1334554382795, std: 19.888312259222232}
  - {step: 2500, mean: 166.21557865546882, std: 4.428900601073536}
  - {step: 5000, mean: 129.17288347566242, std: 21.661249865358947}
  - {step: 7500, mean: 103.15441170435228, std: 39.50157060945709}
  - {step: 10000, mean: 152.79197143178357, std: 72.5793558393673}
  - {step: 12500, mean: 191.69797170433284, std: 9.596812474202068}
  - {step: 15000, mean: 166.50681025449813, std: 19.46576095525016}
  - {step: 17500, mean: 160.6398110445001, std: 46.606010922716436}
  - {step: 20000, mean: 98.4605266466152, std: 35.0432586309687}
  protocol:
    eval_every: 2500
    eval_episodes: 5
    eval_seeds: [10000, 10001, 10002, 10003, 10004]
    deterministic: true
    n_envs: 4
    backend: local
    trained_steps: [20000, 20000]
  steps_per_second: 35.10027338296767
  wall_seconds: 1164.380028697
  hardware: {node: vm, platform: Linux-6.18.44-fc-v1607-x86_64-with-glibc2.36, python: 3.11.7, cpu: AMD
      EPYC, logical_cores: 2, memory_gib: 23.5, torch: 2.13.0+cpu, torch_threads: 1, gpu: null}
  date: '2026-12-13T15:51:34+00:00'
  assets:
    model: myohand
    mujoco_version: 4.0.1
    myohand: {source: myo-sim, myo_sim_version: 0.2.3, model_xml_sha256: 77441c4432463efce4c329598a964b8529bad9dfa1e4b27e2106519f22b052b2}
    env_model_sha256: ab5872498480843f74102af34ce3c6f58551054526c70b72bd2257cfe0f1b062
