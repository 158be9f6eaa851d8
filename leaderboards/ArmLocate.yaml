env: musclebench/ArmLocate-v0
entries: []
