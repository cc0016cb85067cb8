<mujoco model="fleet_3">
  <compiler angle="radian" />
  <option timestep="0.01" integrator="implicitfast" cone="elliptic" />
  <visual>
    <global offwidth="1280" offheight="960" />
  </visual>
  <default>
    <default class="ground">
      <geom type="plane" contype="0" friction="0.8 0 0" />
    </default>
    <default class="goal">
      <site group="1" rgba="0.1 0.8 0.2 0.5" />
    </default>
  </default>
  <asset>
    <texture type="2d" colorspace="auto" name="grid" builtin="checker" rgb1="0.42 0.42 0.42" rgb2="0.36 0.36 0.36" width="512" height="512" />
    <material name="apron" texture="grid" texrepeat="0.5 0.5" texuniform="true" />
    <model name="baggage_2cart" file="../baggage_2cart/model.xml" />
  </asset>
  <worldbody>
    <geom name="ground" class="ground" size="36.6 34.5 0.1" pos="-2.8 0 0" material="apron" />
    <camera name="overview" quat="0.965926 0.258819 0 0" pos="-2.8 -7.18229 12.4401" />
    <light name="sun" castshadow="false" pos="-2.8 0 50" dir="0.276172 0.276172 -0.920575" ambient="0.3 0.3 0.3" diffuse="0.8 0.8 0.8" type="directional" />
    <frame pos="0 -3.5 0">
      <attach model="baggage_2cart" body="tractor" prefix="v0/" />
    </frame>
    <frame pos="0 0 0">
      <attach model="baggage_2cart" body="tractor" prefix="v1/" />
    </frame>
    <frame pos="0 3.5 0">
      <attach model="baggage_2cart" body="tractor" prefix="v2/" />
    </frame>
  </worldbody>
</mujoco>
