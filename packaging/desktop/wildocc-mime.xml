<?xml version="1.0" encoding="UTF-8"?>
<!-- A labels folder written by `wildocc generate` holds manifest.json with
     "tool": "wildocc generate"; a double-click on it opens the studio on the folder. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-wildocc-manifest">
    <comment>WildOcc labels folder manifest</comment>
    <sub-class-of type="application/json"/>
    <magic priority="80">
      <match type="string" value="&quot;tool&quot;: &quot;wildocc generate" offset="0:65536"/>
    </magic>
    <glob pattern="manifest.json" weight="40"/>
    <icon name="wildocc-studio"/>
  </mime-type>
</mime-info>
