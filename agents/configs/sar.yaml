# SAR (Berg et al. 2023) as the paper's baseline: a SAC play phase, synergies from the muscle
# activations of its best rollouts (PCA -> FastICA -> MinMaxScaler(-1, 1), scikit-learn), then
# SAC on the action [synergies, original muscles] blended 0.66 / 0.34 (docs/agents.md, SAR).
# total_timesteps here is the training phase only (Table A.3 "play phase + training phase");
# play_timesteps comes on top of it.
default:
  total_timesteps: 1500000       # 1.5e6 + 1.5e6
  play_timesteps: 1500000        # M, Table A.3 "play phase"
  synergy_dim: 20                # PCA components ("Dimensionality")
  blend_weight: 0.66             # weight of the synergy action; the original action gets 1 - 0.66
  preview_episodes: 100          # stochastic episodes whose returns set the threshold
  return_percentile: 80          # keep episodes whose return exceeds this percentile
  collection_episodes: 2000      # episodes rolled out to collect activations (SAR tutorial default)
  synergy_path: null             # a saved synergy file; required when play_timesteps is 0
envs:
  FullBodyGait:
    play_timesteps: 20000000
    total_timesteps: 30000000    # 2e7 + 3e7
    synergy_dim: 200
  OstrichRun:
    play_timesteps: 2000000
    total_timesteps: 3000000     # 2e6 + 3e6
  # Table A.4: generalization tasks take the synergies of their standard task, M = 0.
  LegsWalkFast: {play_timesteps: 0, total_timesteps: 3000000}
  LegsWalkDiagnal: {play_timesteps: 0, total_timesteps: 3000000}
  MyoLegsWalkHilly: {play_timesteps: 0, total_timesteps: 3000000}
  MyoLegsWalkRough: {play_timesteps: 0, total_timesteps: 3000000}
