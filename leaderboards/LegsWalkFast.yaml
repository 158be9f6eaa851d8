env: musclebench/LegsWalkFast-v0
entries: []
