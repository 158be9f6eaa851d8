env: musclebench/FullBodyGait-v0
entries: []
