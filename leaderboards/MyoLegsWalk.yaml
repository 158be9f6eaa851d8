env: musclebench/MyoLegsWalk-v0
entries: []
