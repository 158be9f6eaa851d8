env: musclebench/LegsWalk-v0
entries: []
