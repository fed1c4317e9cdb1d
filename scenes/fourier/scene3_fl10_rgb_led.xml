<?xml version="1.0"?>
<!-- Fourier measurement scene 3: other ColorChecker reflectances (Ohta 1997) and a rough gold sphere (GGX alpha 0.2, measured eta/k), lit by CIE FL10 at 1 nm (narrow tri-band) and a smaller CIE LED-RGB1 lamp (three narrow LED bands) -->
<!-- Written by scripts/make_scenes.py; edit that script, not this file. -->
<textures_lib>
</textures_lib>
<spectra_lib>
  <spectrum id="0" name="colorchecker_white_9_5" loc="spd/colorchecker_white_9_5.spd" />
  <spectrum id="1" name="colorchecker_neutral_6_5" loc="spd/colorchecker_neutral_6_5.spd" />
  <spectrum id="2" name="colorchecker_purplish_blue" loc="spd/colorchecker_purplish_blue.spd" />
  <spectrum id="3" name="colorchecker_orange_yellow" loc="spd/colorchecker_orange_yellow.spd" />
  <spectrum id="4" name="colorchecker_cyan" loc="spd/colorchecker_cyan.spd" />
  <spectrum id="5" name="colorchecker_foliage" loc="spd/colorchecker_foliage.spd" />
  <spectrum id="6" name="Au_eta" loc="spd/Au_eta.spd" />
  <spectrum id="7" name="Au_k" loc="spd/Au_k.spd" />
  <spectrum id="8" name="cie_fl10" loc="spd/cie_fl10.spd" />
  <spectrum id="9" name="cie_led_rgb1" loc="spd/cie_led_rgb1.spd" />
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
      <spectrum id="1" type="ref" />
    </reflectance>
  </material>
  <material id="3" name="left_wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="2" type="ref" />
    </reflectance>
  </material>
  <material id="4" name="right_wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="3" type="ref" />
    </reflectance>
  </material>
  <material id="5" name="short_box" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="4" type="ref" />
    </reflectance>
  </material>
  <material id="6" name="tall_box" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="5" type="ref" />
    </reflectance>
  </material>
  <material id="7" name="gold_sphere" type="rough_conductor">
    <bsdf type="ggx" />
    <alpha val="0.2" />
    <eta val="1">
      <spectrum id="6" type="ref" />
    </eta>
    <k val="1">
      <spectrum id="7" type="ref" />
    </k>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="room" type="vsgf" bytesize="1304" loc="meshes/room.vsgf" offset="0" vertNum="20" triNum="10" />
  <mesh id="1" name="boxes_sphere" type="vsgf" bytesize="107024" loc="meshes/boxes_sphere.vsgf" offset="0" vertNum="1273" triNum="2232" />
</geometry_lib>
<lights_lib>
  <light id="0" name="lamp_fl10" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="0.9" half_width="0.9" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="8" type="ref" />
      </color>
      <multiplier val="16" />
    </intensity>
  </light>
  <light id="1" name="lamp_led_rgb1" type="area" shape="rect" distribution="diffuse" visible="1">
    <size half_length="0.4" half_width="0.4" />
    <intensity>
      <color val="1 1 1">
        <spectrum id="9" type="ref" />
      </color>
      <multiplier val="24" />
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
    <instance id="0" mesh_id="0" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance id="1" mesh_id="1" rmap_id="-1" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" />
    <instance_light id="0" light_id="0" matrix="1 0 0 -0.8 0 1 0 3.95 0 0 1 0.3 0 0 0 1" lgroup_id="-1" />
    <instance_light id="1" light_id="1" matrix="1 0 0 2.2 0 1 0 3.95 0 0 1 -1.5 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
