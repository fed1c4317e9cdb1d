<!--hf-fuzz-root:fooc="meshes/sphere_r2_inward.vsgf" offset="0" vertNum="8385" triNum="16128" />
</geometry_lib>
<lights_lib>
  <light id="0" name="point" type="point" shape="point" distrurier-->
<?xml version="1.0"?>
<!-- Analytic test: an omni point light of radiant intensity I = 4 (flat spectrum 1 x multiplier 4) at the centre of a diffuse sphere of radius r = 2, reflectance rho = 0.5 (flat), inward normals, camera inside. Direct radiance on the wall (rho/pi) I/r^2 = 0.159155; with all bounces L = (rho/pi)(I/r^2)/(1-rho) = 0.stribution="omni" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="1" type="ref" />
      </color>
      <multiplier val="4" />
    </intensity>
   <spectrum id="0" name="uniform05" loc="spd/uniform05.spd" />
  <spectrum id="1" name="uniform1" loc="spd/uniform1.spd" />
</spectra_lib>
<materials_lib>
  <material id="0" name="wall" type="diffuse">
    <bsdf type="lambert" />
    <reflectance val="1">
      <spectrum id="0" type="ref" />
    </reflectance>
  </material>
</materials_lib>
<geometry_lib>
  <mesh id="0" name="sphere_inside" type="vsgf" bytesize="727632" loc="meshes/sphere_r2_inward.vsgf" offset="0" vertNum="8385" triNum="16128" />
</geometry_lib>
<lights_lib>
  <light id="0" name="point" type="point" shape="point" distribution="omni" visible="1">
    <intensity>
      <color val="1 1 1">
        <spectrum id="1" type="ref" />
      </color>
      <multiplier val="4" />
    </intensity>
  </light>
</lights_lib>
<cam_lib>
  <camera id="0" name="camera" type="uvn">
    <fov>60</fov>
    <nearClipPlane>0.01</nearClipPlane>
    <farClipPlane>100.0</farClipPlane>
    <position>0 0 1</position>
    <look_at>0 0 -1</look_at>
    <up>0 1 0</up>
  </camera>
</cam_lib>
<render_lib>
  <render_settings type="HydraModern" id="0">
    <
    <instance_light id="0" light_id="0" matrix="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1" lgroup_id="-1" />
  </scene>
</scenes>
