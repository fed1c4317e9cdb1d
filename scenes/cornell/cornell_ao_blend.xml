<?xml version="1.0"?>
<!-- The spectral Cornell box (cornell.xml) with the boxes in nested hydra_blend materials masked by
     AmbOcc procedural textures, as the 3ds Max exporter writes them (HydraAPI-tests 328_AO_2_blends
     has the same structure): "boxes" = blend(top = blend(top body, bottom edge, mask AO hemisphere
     "down": convex edges), bottom dirt, mask AO hemisphere "up": creases against the floor and walls).
     Two AO textures at every box hit, each tracing 4 rays per hit: the determinism tests
     (tests/integrators/test_render_determinism.cpp) render it twice and with 1 and 2 threads.
     Written by hand (not by scripts/make_scenes.py); the proctex files are never read. -->
<textures_lib>
  <texture id="0" name="AmbOcc" type="proc">
    <code file="c:/[Hydra]/pluginFiles/ProceduralTextures/AmbOcc.c" main="main" loc="data/proctex_00000.c" />
  </texture>
  <texture id="1" name="AmbOcc" type="proc">
    <code file="c:/[Hydra]/pluginFiles/ProceduralTextures/AmbOcc.c" main="main" loc="data/proctex_00001.c" />
  </texture>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="cornell_white" loc="spd/cornell_white.spd" />
  <spectrum id="1" name="cornell_red" loc="spd/cornell_red.spd" />
  <spectrum id="2" name="cornell_green" loc="spd/cornell_green.spd" />
  <spectrum id="3" name="cie_d65" loc="spd/cie_d65.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="floor" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="1" name="ceiling" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="2" name="back_wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
  <material id="3" name="left_wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="1" type="ref" />
    </reflectance>
  </material>
  <material id="4" name="right_wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="2" type="ref" />
    </reflectance>
  </material>
  <material id="5" name="boxes_edges" type="hydra_blend" node_top="7" node_bottom="8">
    <blend type="mask_blend">
      <mask val="1">
        <texture id="0" type="texref_proc">
          <arg id="0" name="colorHit" type="float3" size="1" val="0 0 0" />
          <arg id="1" name="texHit" type="sampler2D" size="1" val="-1" />
          <arg id="2" name="colorMiss" type="float3" size="1" val="1 1 1" />
          <arg id="3" name="texMiss" type="sampler2D" size="1" val="-1" />
          <arg id="4" name="falloffPower" type="float" size="1" val="5" />
          <ao length="0.5" local="false" hemisphere="down" />
        </texture>
      </mask>
    </blend>
  </material>
  <material id="6" name="boxes" type="hydra_blend" node_top="5" node_bottom="9">
    <blend type="mask_blend">
      <mask val="1">
        <texture id="1" type="texref_proc">
          <arg id="0" name="colorHit" type="float3" size="1" val="0 0 0" />
          <arg id="1" name="texHit" type="sampler2D" size="1" val="-1" />
          <arg id="2" name="colorMiss" type="float3" size="1" val="1 1 1" />
          <arg id="3" name="texMiss" type="sampler2D" size="1" val="-1" />
          <arg id="4" name="falloffPower" type="float" size="1" val="1" />
          <ao length="0.8" local="false" hemisphere="up" />
        </texture>
      </mask>
    </blend>
  </material>
  <material id="7" name="body" type="hydra_material">
    <diffuse brdf_type="lambert">
      <color val="0.7 0.7 0.7" />
    </diffuse>
  </material>
  <material id="8" name="edge" type="hydra_material">
    <diffuse brdf_type="lambert">
      <color val="0.22 0.69 0.7" />
    </diffuse>
  </material>
  <material id="9" name="dirt" type="hydra_material">
    <diffuse brdf_type="lambert">
      <color val="0.4 0.12 0.02" />
    </diffuse>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="room" type="vsgf" bytesize="1304" loc="meshes/room.vsgf" offset="0" vertNum="20" triNum="10" />
  <mesh id="1" name="boxes" type="vsgf" bytesize="3096" loc="meshes/boxes.vsgf" offset="0" vertNum="48" triNum="24" />
</geometry_lib>
<lights_lib>
  <light id="0" name="ceiling_lamp" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1" half_width="1" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="3" type="ref" />
      </color>
      <multiplier val="16" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>45</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 0 14</position>
    <look_at>0 0 0</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <width>256</width>
    <height>256</height>
    <trace_depth>6</trace_depth>
    <diff_trace_depth>6</diff_trace_depth>
    <maxRaysPerPixel>64</maxRaysPerPixel>
    <integrator type="spectral" />
  </render_settings>
</render_lib>
<scenes>
  <scene id="0" name="scene" discard="1">
    <remap_lists>
      <remap_list id="0" size="4" val="5 6 6 6 " />
    </remap_lists>
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 3.95 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
