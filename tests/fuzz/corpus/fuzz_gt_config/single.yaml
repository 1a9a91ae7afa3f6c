mode: single
vote: nearest
k: 5
window: 50
trim: none
voxelize: vertices
