<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.wildocc.Studio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>WildOcc Studio</name>
  <summary>Build, inspect and correct occupancy ground truth of off-road scenes</summary>
  <description>
    <p>
      WildOcc Studio generates 3D semantic occupancy ground truth from RELLIS-3D LiDAR sequences
      (multi-frame aggregation, coarse-to-fine Poisson reconstruction, voxelization and a k-NN vote),
      shows scans, meshes, voxel grids and camera images side by side, and lets a person correct the
      labels with brushes, boxes and undo.
    </p>
    <p>
      The wildocc command line runs every batch job: synthesizing test worlds, generating and converting
      labels, scoring predictions, and training the OFFOcc occupancy network.
    </p>
  </description>
  <launchable type="desktop-id">wildocc-studio.desktop</launchable>
  <provides>
    <binary>wildocc-studio</binary>
    <mediatype>application/x-wildocc-manifest</mediatype>
  </provides>
  <categories>
    <category>Science</category>
    <category>DataVisualization</category>
  </categories>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-18"/>
  </releases>
  <content_rating type="oars-1.1"/>
</component>
