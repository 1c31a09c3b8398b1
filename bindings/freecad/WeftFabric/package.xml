<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>WeftFabric</name>
  <description>Flatten faces of solids or meshes as woven fabric (Chebyshev nets) with weft: outline, seam allowance, grain line and yarn isolines in the document and as DXF.</description>
  <version>@VERSION@</version>
  <date>@DATE@</date>
  <!-- The Addon Manager requires an e-mail address; set the real one before publishing. -->
  <maintainer email="maintainers@weft.invalid">weft</maintainer>
  <license>MIT OR Apache-2.0</license>
  <icon>Resources/icons/WeftFabric.svg</icon>
  <content>
    <workbench>
      <name>WeftFabric</name>
      <classname>WeftFabricWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>Resources/icons/WeftFabric.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <tag>fabric</tag>
      <tag>flattening</tag>
      <tag>sewing pattern</tag>
    </workbench>
  </content>
</package>
