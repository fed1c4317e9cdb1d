<?xml version="1.0"?>
<!-- Colour-chart texture: a diffuse quad with a saturated 4x4 sRGB colour chart (textures/chart_saturated_4x4.png; colours listed in scripts/make_scenes.py) under a white sky (RGB 1 1 1, i.e. D65-shaped); the camera looks straight at it, each patch 16x16 pixels -->
<!-- Written by scripts/make_scenes.py; edit that script, not this file. -->
<textures_lib>
  <texture id="0" name="chart_saturated_4x4" loc="textures/chart_saturated_4x4.png" />
</textures_lib>
<spectra_lib>
</spectra_lib>
<materials_lib>
  <material id="0" name="chart" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <texture id="0" type="texref" addressing_mode_u="clamp" addressing_mode_v="clamp" />
    </reflectance>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="chart" type="vsgf" bytesize="280" loc="meshes/chart_quad.vsgf" offset="0" vertNum="4" triNum="2" />
</geometry_lib>
<lights_lib>
  <light id="0" name="sky" type="sky" shape="point" distribution="uniform" visible="1">
    <intensity>
      <color val="1 1 1" />
      <multiplier val="1" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>28.0725</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 0 4</position>
    <look_at>0 0 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>64</width>
    <height>64</height>
    <trace_depth>2</trace_depth>
    <diff_trace_depth>2</diff_trace_depth>
    <maxRaysPerPixel>64</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
