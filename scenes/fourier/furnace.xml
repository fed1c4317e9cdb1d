<?xml version="1.0"?>
<!-- Furnace test: a diffuse sphere of reflectance 1 (radius 1) in a constant sky of radiance 1 (flat spectrum). Expected: radiance 1 at every pixel and every wavelength. -->
<!-- Written by scripts/make_scenes.py; edit that script, not this file. -->
<textures_lib>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="uniform1" loc="spd/uniform1.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="white1" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="sphere" type="vsgf" bytesize="410576" loc="meshes/sphere_r1.vsgf" offset="0" vertNum="4753" triNum="9024" />
</geometry_lib>
<lights_lib>
  <light id="0" name="sky" type="sky" shape="point" distribution="uniform" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="0" type="ref" />
      </color>
      <multiplier val="1" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>45</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 0 4</position>
    <look_at>0 0 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>256</width>
    <height>256</height>
    <trace_depth>8</trace_depth>
    <diff_trace_depth>8</diff_trace_depth>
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
