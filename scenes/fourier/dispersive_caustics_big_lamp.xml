<?xml version="1.0"?>
<!-- Dispersive caustics, big-lamp variant of dispersive_caustics.xml (hand-edited copy): the rect lamp 3x3 (half size 1.5) at multiplier 4, the D65 sky at 0.3; used for the noise measurements of docs/integrators.md ("Dispersive caustics") -->
<!-- Not written by scripts/make_scenes.py. -->
<textures_lib>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="colorchecker_white_9_5" loc="spd/colorchecker_white_9_5.spd" />
  <spectrum id="1" name="glass_sf11_n" loc="spd/glass_sf11_n.spd" />
  <spectrum id="2" name="cie_d65" loc="spd/cie_d65.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="floor" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="1" name="sf11" type="dielectric">
    <int_ior val="1.78">
      <spectrum id="1" type="ref" />
    </int_ior>
    <ext_ior val="1" />
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="floor" type="vsgf" bytesize="280" loc="meshes/caustic_floor.vsgf" offset="0" vertNum="4" triNum="2" />
  <mesh id="1" name="sphere" type="vsgf" bytesize="727632" loc="meshes/caustic_sphere.vsgf" offset="0" vertNum="8385" triNum="16128" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1.5" half_width="1.5" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="2" type="ref" />
      </color>
      <multiplier val="4" />
    </intensity>
  </light>
  <light id="1" name="sky" type="sky" shape="point" distribution="uniform" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="2" type="ref" />
      </color>
      <multiplier val="0.3" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>40</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 5 5</position>
    <look_at>0 0.4 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>64</width>
    <height>64</height>
    <trace_depth>8</trace_depth>
    <diff_trace_depth>3</diff_trace_depth>
    <maxRaysPerPixel>256</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 7 0 0 1 -2.5 0 0 0 1" lgroup_id="-1" />
    <instance_light id="1" light_id="1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
