env: musclebench/MyoHandReorient100-v0
entries: []
