# wildocc generate --config resources/configs/generate-by-size.yaml
# The most accurate ground truth measured against the synthetic truth at the
# paper's 400-scan window (docs/ground-truth-pipeline.md, "Trees in a mesh of
# their own"); the keys not named here keep generate.yaml's defaults.
cell_ground: 0.15                     # finest Poisson cell (m): the depth follows each mesh's extent
cell_non_ground: 0.08
own_mesh_classes: [tree]              # trees a Poisson mesh of their own, apart from the other non-ground
surface_thin_classes: {tree: 0.16}    # their Poisson input one point per 16 cm cell (the rest: 12 cm)
trim_density_quantile_non_ground: 0.5 # the other non-ground mesh trimmed harder: its Poisson skin
