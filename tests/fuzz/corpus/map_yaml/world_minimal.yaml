walls: tiny.yaml
start: [1.5, -1.5, 0.0]
