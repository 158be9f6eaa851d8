env: musclebench/MyoLegsWalkRough-v0
entries: []
