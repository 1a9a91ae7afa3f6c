mode: c2f
cell_ground: 0.2
cell_non_ground: 0.1
