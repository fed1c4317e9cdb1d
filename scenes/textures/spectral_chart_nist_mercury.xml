<?xml version="1.0"?>
<!-- The ColorChecker chart of spectral_chart.xml under a lamp with peaks: NIST CQS 7.4 mercury lamp (5 nm),
     luminance 1 (spd/nist_mercury.spd, from data/spectra). Used by the control-variate experiment
     (docs/spectral-cv.md, scripts/cv_chart_render.sh) and the spectral_cv tests. -->
<textures_lib>
  <texture id="0" name="colorchecker_5nm" loc="colorchecker_5nm.exr" />
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="nist_mercury" loc="spd/nist_mercury.spd" />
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
  <mesh id="0" name="plane" type="vsgf" loc="meshes/plane.vsgf" vertNum="4" triNum="2" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1.5" half_width="1.5" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="0" type="ref" />
      </color>
      <multiplier val="4" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>40</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 2.5 0</position>
    <look_at>0 0 0</look_at>
    <up>0 0 -1</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>256</width>
    <height>192</height>
    <trace_depth>4</trace_depth>
    <diff_trace_depth>4</diff_trace_depth>
    <maxRaysPerPixel>64</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1.2 0 0 0 0 1 0 0 0 0 0.9 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 3 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
