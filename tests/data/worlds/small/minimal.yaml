walls: walls_map.yaml
start: [1.0, 1.0, 0.0]
