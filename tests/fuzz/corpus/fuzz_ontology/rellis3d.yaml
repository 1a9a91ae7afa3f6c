# RELLIS-3D ontology and the WildOcc occupancy map (SPEC §1).
# Loaded and validated by core/ontology; every raw class must appear once.
# `occupancy` is the WildOcc class a raw class maps to: 1..7 evaluated classes,
# 8 "other" (occupied, counts for geometry IoU only), 255 ignore.
name: RELLIS-3D
raw_classes:
  - {id: 0,  name: void,     color: [0, 0, 0],       occupancy: ignore}
  - {id: 1,  name: dirt,     color: [108, 64, 20],   occupancy: other}
  - {id: 3,  name: grass,    color: [0, 102, 0],     occupancy: grass}
  - {id: 4,  name: tree,     color: [0, 255, 0],     occupancy: tree}
  - {id: 5,  name: pole,     color: [0, 153, 153],   occupancy: other}
  - {id: 6,  name: water,    color: [0, 128, 255],   occupancy: other}
  - {id: 7,  name: sky,      color: [0, 0, 255],     occupancy: ignore}
  - {id: 8,  name: vehicle,  color: [255, 255, 0],   occupancy: other, dynamic: true}
  - {id: 9,  name: object,   color: [255, 0, 127],   occupancy: other}
  - {id: 10, name: asphalt,  color: [64, 64, 64],    occupancy: other}
  - {id: 12, name: building, color: [255, 0, 0],     occupancy: other}
  - {id: 15, name: log,      color: [102, 0, 0],     occupancy: other}
  - {id: 17, name: person,   color: [204, 153, 255], occupancy: other, dynamic: true}
  - {id: 18, name: fence,    color: [102, 0, 204],   occupancy: other}
  - {id: 19, name: bush,     color: [255, 153, 204], occupancy: bush}
  - {id: 23, name: concrete, color: [170, 170, 170], occupancy: other}
  - {id: 27, name: barrier,  color: [41, 121, 255],  occupancy: barrier}
  - {id: 31, name: puddle,   color: [134, 255, 239], occupancy: puddle}
  - {id: 33, name: mud,      color: [99, 66, 34],    occupancy: mud}
  - {id: 34, name: rubble,   color: [110, 22, 138],  occupancy: rubble}

# WildOcc occupancy classes, in the paper's column order.
# `evaluated: true` classes enter mIoU; `other` counts for geometry IoU only.
occupancy_classes:
  - {id: 0,   name: empty,   color: [255, 255, 255]}
  - {id: 1,   name: grass,   color: [0, 102, 0],     evaluated: true}
  - {id: 2,   name: tree,    color: [0, 255, 0],     evaluated: true}
  - {id: 3,   name: bush,    color: [255, 153, 204], evaluated: true}
  - {id: 4,   name: puddle,  color: [134, 255, 239], evaluated: true}
  - {id: 5,   name: mud,     color: [99, 66, 34],    evaluated: true}
  - {id: 6,   name: barrier, color: [41, 121, 255],  evaluated: true}
  - {id: 7,   name: rubble,  color: [110, 22, 138],  evaluated: true}
  - {id: 8,   name: other,   color: [160, 160, 160]}
  - {id: 255, name: ignore,  color: [0, 0, 0]}
