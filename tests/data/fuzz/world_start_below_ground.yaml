bounds: {min: [-5, -5, -5], max: [5, 5, 3]}
start: {position: [0, 0, -3]}
