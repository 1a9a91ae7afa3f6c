# wildocc generate --config resources/configs/generate.yaml
# The defaults, written out. Every key is optional.
window: 400                 # consecutive scans reconstructed at once (paper: 400)
mode: c2f                   # c2f: coarse ground + fine non-ground Poisson (paper); single: one whole-scene Poisson
ground_classes: [grass, dirt, mud, puddle, water, asphalt, concrete]
thin_ground: 0.10           # one point per cell of this size (m), before Poisson
thin_non_ground: 0.04
surface_thin_ground: 0      # > 0: Poisson gets one point per cell of this size (m); the vote keeps them all
surface_thin_non_ground: 0.12
surface_thin_classes: {tree: 0.16}  # raw class: its own Poisson-input cell (m) instead of the two above
crop_margin: 2.0            # keep points within the window's grids grown by this (m)
normal_k: 50                # neighbours for normals (k = 20 leaves 21 % of ground normals > 30° off)
depth_ground: 8             # used where cell_ground is 0 (paper: 8; generate-paper-depths.yaml)
depth_non_ground: 10        # used where cell_non_ground is 0 (paper: 13; 10 scored the same against the truth at a third of the time)
depth_single: 10            # SurroundOcc's baseline: 10–11
cell_ground: 0.15           # > 0: finest Poisson cell (m), the depth follows the mesh's extent; 0: depth_ground. Naming a depth alone sets its cell to 0
cell_non_ground: 0.08       # the same for the non-ground meshes (0: depth_non_ground)
cell_single: 0              # and for single mode (0: depth_single)
cell_own_mesh: 0.12         # the same for the own_mesh_classes meshes (0: cell_non_ground)
tile: 0                     # > 0: reconstruct each mesh in square XY tiles of this side (m); 0: one mesh
tile_non_ground: 0          # > 0: tile the non-ground mesh alone, tiles of this side (m), instead of `tile`
tile_margin: 3.0            # each tile also takes its neighbours' points this far around it (m)
own_mesh_classes: [tree]    # raw non-ground classes reconstructed as a Poisson mesh of their own
occupy_points: all          # none (the paper) | non_ground | all: voxels holding a window point are occupied besides the mesh's
unlabelled_points: drop     # returns of an ignore class (void, sky): drop | geometry (meshes only, not the vote) | vote (255 where they win)
trim: both                  # distance | density | both | none (both scored best against the truth)
trim_distance_ground: 0.30  # drop faces whose centroid is farther than this from every input point (m)
trim_distance_non_ground: 0.15
trim_density_quantile: 0.10 # drop vertices below this quantile of Poisson density (SurroundOcc's 0.1)
trim_density_quantile_non_ground: 0.5  # >= 0: the non-ground mesh's own quantile (what own_mesh_classes leaves of it); -1: the one above
min_piece_faces: 50         # after trimming, drop mesh pieces of fewer faces than this (0: keep every piece)
voxelize: faces             # faces: exact triangle-box rasterization; vertices: SurroundOcc's binning
vote: knn                   # knn: majority of the k nearest labelled points; nearest: SurroundOcc
k: 15
masks: true                 # NNNNNN_masks.npz per scan: mask_lidar, the voxels the window's LiDAR rays passed through or ended in (--no-masks)
memory_cap_gb: 0            # 0: 70 % of the memory available at start
