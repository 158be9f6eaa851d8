env: musclebench/MyoLegsWalkHilly-v0
entries: []
