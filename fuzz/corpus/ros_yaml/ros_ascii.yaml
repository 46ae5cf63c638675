image: ros_ascii.pgm
resolution: 1.0
origin: [0.0, 0.0, 0.0]
negate: 1
occupied_thresh: 0.65
free_thresh: 0.196
