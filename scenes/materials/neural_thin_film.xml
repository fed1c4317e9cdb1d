<?xml version="1.0"?>
<!-- Neural Fresnel test: a soap bubble (thin_film, transparent: air | soap film eta 1.33, thickness map 100-600 nm | air) and a rough gold sphere (rough_conductor, GGX alpha 0.2), both with <fresnel type="neural"/> (change it to type="exact" for the exact models), on a diffuse floor (0.5), lit by CIE D65: a square area lamp and a dim sky. Written by scripts/make_material_scenes.py. -->
<!-- Written by scripts/make_material_scenes.py; edit that script, not this file. -->
<textures_lib>
  <texture id="0" name="bubble_thickness" loc="textures/bubble_thickness.image4ub" offset="8" bytesize="131080" width="256" height="128" />
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="uniform05" loc="spd/uniform05.spd" />
  <spectrum id="1" name="Au_eta" loc="spd/Au_eta.spd" />
  <spectrum id="2" name="Au_k" loc="spd/Au_k.spd" />
  <spectrum id="3" name="cie_d65" loc="spd/cie_d65.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="floor" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="1" name="bubble" type="thin_film">
    <bsdf type="ggx" />
    <alpha val="0" />
    <transparent val="1" />
    <eta val="1" />
    <k val="0" />
    <ext_ior val="1" />
    <layers>
      <layer>
        <thickness val="300" />
        <eta val="1.33" />
      </layer>
    </layers>
    <thickness_map min="100" max="600">
      <texture id="0" type="texref" input_gamma="1" addressing_mode_v="clamp" />
    </thickness_map>
    <fresnel type="neural" loc="neural/soap_film.hfnn" />
  </material>
  <material id="2" name="gold" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.2" />
    <fresnel type="neural" loc="neural/gold.hfnn" />
    <eta val="1">
      <spectrum id="1" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="2" type="ref" />
    </k>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="floor" type="vsgf" bytesize="280" loc="meshes/floor.vsgf" offset="0" vertNum="4" triNum="2" />
  <mesh id="1" name="bubble" type="vsgf" bytesize="410576" loc="meshes/bubble.vsgf" offset="0" vertNum="4753" triNum="9024" />
  <mesh id="2" name="gold_sphere" type="vsgf" bytesize="183632" loc="meshes/gold_sphere.vsgf" offset="0" vertNum="2145" triNum="3968" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1.2" half_width="1.2" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="3" type="ref" />
      </color>
      <multiplier val="12" />
    </intensity>
  </light>
  <light id="1" name="sky" type="sky" shape="point" distribution="uniform" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="3" type="ref" />
      </color>
      <multiplier val="0.25" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>36</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 1.7 6.8</position>
    <look_at>0.1 1 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>128</width>
    <height>96</height>
    <trace_depth>8</trace_depth>
    <diff_trace_depth>4</diff_trace_depth>
    <maxRaysPerPixel>256</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="2" mesh_id="2" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 -1 0 1 0 5 0 0 1 2.5 0 0 0 1" lgroup_id="-1" />
    <instance_light id="1" light_id="1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
