# DynSyn-SAC: the SAC settings of sac.yaml plus the dynamical-synergy parameters of Tables A.3/A.4.
# c(t) = min(max(k_D (t - a_D), 0), kappa): the bound on the correction weights grows linearly
# from 0 at t = a_D (docs/decisions.md, "Agents": the paper's "k_D t + a_D" is a typo).
default:
  weight_start: 1000000          # a_D
  weight_rate: 5.0e-8            # k_D: c reaches kappa = 0.1 at t = a_D + kappa / k_D = 3e6
  weight_scale: 0.1              # kappa, hard-coded in DS; weight = 1 + clip(kappa tanh(w), -c, c)
  weight_log_std: 0.5            # fixed, state-independent log std of the weight head (DS)
  # shared: the weight head is a linear layer on the actor's trunk, as the upstream code whose
  # results the paper reports; separate: its own MLP, as Figure 4 draws it (docs/decisions.md).
  weight_network: shared
  # The representation (docs/agents.md, "Ablations (paper Figure 7)"). groups: list of lists of
  # muscle indices, a generated JSON's path, "random" (a seeded random partition, Figure 7b), or
  # null = the shipped file.
  groups: null
  n_groups: null                 # K groups: Algorithm 1 for K (Figure 7a), or random into K; null = the shipped count (N_g, Table A.3)
  groups_seed: null              # seed of groups: random; null = the run's training seed (one partition per seed)
  generation_steps: null         # N_s of a generated grouping (n_groups); null = the model's, 5e5 frames (Sec. 5.1)
envs:
  FullBodyGait:
    weight_start: 30000000
    weight_rate: 5.0e-9
  # Table A.4 prints k_D = 5e-6 for the generalization tasks, which would reach the full bound
  # 20 000 steps after a_D; DS's hilly/rough configs use 5e-8 like the standard tasks. We follow
  # DS (same schedule as the standard task the representation comes from).
  LegsWalkFast: {weight_rate: 5.0e-8}
  LegsWalkDiagnal: {weight_rate: 5.0e-8}
  MyoLegsWalkHilly: {weight_rate: 5.0e-8}
  MyoLegsWalkRough: {weight_rate: 5.0e-8}
