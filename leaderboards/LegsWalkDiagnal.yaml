env: musclebench/LegsWalkDiagnal-v0
entries: []
