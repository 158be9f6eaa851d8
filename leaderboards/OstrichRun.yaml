env: musclebench/OstrichRun-v0
entries: []
