walls: no_such_map.yaml
start: [2.0, 2.0, 0.0]
