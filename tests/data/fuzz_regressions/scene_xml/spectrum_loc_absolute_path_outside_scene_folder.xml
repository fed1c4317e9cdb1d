<!--hf-fuzz-root:fourier-->
<?xml version="1.0"?>
<!-- Fourier measurement scene 2: ColorChecker reflectances (Ohta 1997) on every surface and a sphere, lit by CIE FL12 at 1 nm (narrow emission lines) -->
<!-- Written by scripts/make_scenes.py; edit that script, not this file. -->
<textures_lib>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="colorchecker_white_9_5" loc="spd/colorchecker_white_9_5.spd" />
  <spectrum id="1" name="colorchecker_neutral_8" loc="/dspcolorchecker_neutral_8.spd" />
  <spectrum id="2" name="colorchecker_red" loc="spd/colorchecker_red.spd" />
  <spectrum id="3" name="colorchecker_green" loc="spd/colorchecker_green.spd" />
  <spectrum id="4" name="colorchecker_yellow" loc="spd/colorchecker_yellow.spd" />
  <spectrum id="5" name="colorchecker_blue" loc="spd/colorchecker_blue.spd" />
  <spectrum id="6" name="colorchecker_magenta" loc="spd/colorchecker_magenta.spd" />
  <spectrum id="7" name="cie_fl12" loc="spd/cie_fl12.spd" />
</spectra_lib>aterials_lib>
<geometry_lib>
  <mesh id="0" name="room" type="vsgf" bytesize="1304" loc="meshes/room.vsgf" offset="0" vertNum="20" triNum="10" />
  <mesh id="1" name="boxes_sphere" type="vsgf" bytesize="107024" loc="meshes/boxes_sphere.vsgf" offset="0" vertNum="1273" triNum="2232" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp_fl12" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="1" half_width="1" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="7" type="ref" />
      </color>
      <multiplier val="16" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>45</fov>
    <nearClipPlane>°.01</nearClipPlane>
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
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 3.95 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
