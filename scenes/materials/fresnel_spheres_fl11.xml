<?xml version="1.0"?>
<!-- Fresnel test: rough conductors (GGX alpha 0.15) gold, copper, silver, aluminium (eta/k from data/spectra/ior) on a diffuse floor (0.5), lit by CIE FL11 (tri-band fluorescent, narrow peaks): a square area lamp above and a dim sky of the same spectrum. Written by scripts/make_material_scenes.py. -->
<!-- Written by scripts/make_material_scenes.py; edit that script, not this file. -->
<textures_lib>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="uniform05" loc="spd/uniform05.spd" />
  <spectrum id="1" name="Au_eta" loc="spd/Au_eta.spd" />
  <spectrum id="2" name="Au_k" loc="spd/Au_k.spd" />
  <spectrum id="3" name="Cu_eta" loc="spd/Cu_eta.spd" />
  <spectrum id="4" name="Cu_k" loc="spd/Cu_k.spd" />
  <spectrum id="5" name="Ag_eta" loc="spd/Ag_eta.spd" />
  <spectrum id="6" name="Ag_k" loc="spd/Ag_k.spd" />
  <spectrum id="7" name="Al_eta" loc="spd/Al_eta.spd" />
  <spectrum id="8" name="Al_k" loc="spd/Al_k.spd" />
  <spectrum id="9" name="cie_fl11" loc="spd/cie_fl11.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="floor" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="1" name="gold" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.15" />
    <fresnel type="exact" />
    <eta val="1">
      <spectrum id="1" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="2" type="ref" />
    </k>
  </material>
  <material id="2" name="copper" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.15" />
    <fresnel type="exact" />
    <eta val="1">
      <spectrum id="3" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="4" type="ref" />
    </k>
  </material>
  <material id="3" name="silver" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.15" />
    <fresnel type="exact" />
    <eta val="1">
      <spectrum id="5" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="6" type="ref" />
    </k>
  </material>
  <material id="4" name="aluminium" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.15" />
    <fresnel type="exact" />
    <eta val="1">
      <spectrum id="7" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="8" type="ref" />
    </k>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="floor" type="vsgf" bytesize="280" loc="meshes/floor.vsgf" offset="0" vertNum="4" triNum="2" />
  <mesh id="1" name="spheres" type="vsgf" bytesize="734456" loc="meshes/spheres.vsgf" offset="0" vertNum="8580" triNum="15872" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1.2" half_width="1.2" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="9" type="ref" />
      </color>
      <multiplier val="12" />
    </intensity>
  </light>
  <light id="1" name="sky" type="sky" shape="point" distribution="uniform" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="9" type="ref" />
      </color>
      <multiplier val="0.15" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>36</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 2.2 7.5</position>
    <look_at>0 0.7 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>96</width>
    <height>96</height>
    <trace_depth>6</trace_depth>
    <diff_trace_depth>6</diff_trace_depth>
    <maxRaysPerPixel>64</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 -1 0 1 0 5 0 0 1 2 0 0 0 1" lgroup_id="-1" />
    <instance_light id="1" light_id="1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
