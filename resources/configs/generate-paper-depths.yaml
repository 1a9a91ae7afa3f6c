# wildocc generate --config resources/configs/generate-paper-depths.yaml
# The paper's Poisson depths (ground 8, non-ground 10, where the paper has 13:
# depth 10 scored the same against the synthetic truth at a third of the time),
# one non-ground mesh, one density quantile: the defaults before resolution by
# size (issue 14). The keys not named here keep generate.yaml's defaults.
depth_ground: 8                       # naming a depth sets its cell to 0: the depth is used
depth_non_ground: 10
surface_thin_classes: {}              # every non-ground class thinned to surface_thin_non_ground
own_mesh_classes: []                  # trees in the one non-ground mesh
cell_own_mesh: 0
trim_density_quantile_non_ground: -1  # that mesh trimmed at trim_density_quantile
