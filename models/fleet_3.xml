<mujoco model="fleet_3">
  <compiler angle="radian"/>

  <option timestep="0.01" integrator="implicitfast" cone="elliptic"/>

  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>

  <default>
    <default class="ground">
      <geom type="plane" contype="0" friction="0.8 0 0"/>
    </default>
    <default class="goal">
      <site group="1" rgba="0.1 0.8 0.2 0.5"/>
    </default>
    <default class="v0/main">
      <default class="v0/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="v0/tyre">
          <geom type="cylinder" rgba="0.08 0.08 0.08 1"/>
        </default>
        <default class="v0/hub">
          <geom type="cylinder" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v0/spoke">
          <geom type="box" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v0/drawbar">
          <geom type="capsule" rgba="0.9 0.78 0.1 1"/>
        </default>
        <default class="v0/bed">
          <geom type="box" rgba="0.3 0.45 0.7 1"/>
        </default>
        <default class="v0/deck">
          <geom type="box" rgba="0.2 0.28 0.45 1"/>
        </default>
        <default class="v0/paint">
          <geom type="box" rgba="0.95 0.65 0.1 1"/>
        </default>
        <default class="v0/trim">
          <geom type="box" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v0/frame">
          <geom type="capsule" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v0/steering_wheel">
          <geom type="cylinder" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v0/seat">
          <geom type="box" rgba="0.05 0.05 0.05 1"/>
        </default>
        <default class="v0/lamp">
          <geom rgba="1 0.95 0.7 1"/>
        </default>
        <default class="v0/beacon">
          <geom rgba="1 0.5 0 1"/>
        </default>
      </default>
      <default class="v0/wheel">
        <geom conaffinity="0" group="3" friction="0.8 0 0" rgba="0.5 0.5 0.5 0.3" density="0"/>
      </default>
      <default class="v0/wheel_spin">
        <joint armature="0.01" damping="0.3" axis="0 1 0"/>
      </default>
      <default class="v0/steer">
        <joint range="-1.09155 1.09155" armature="0.2" limited="true"/>
      </default>
      <default class="v0/hitch">
        <joint range="-1.74533 1.74533" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v0/hitch_pitch">
        <joint range="-0.349066 0.349066" armature="0.5" damping="10" axis="0 1 0" limited="true"/>
      </default>
      <default class="v0/turntable">
        <joint range="-1.39626 1.39626" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v0/axle">
        <site size="0.06 0 0" group="4" rgba="1 0.1 0.1 1"/>
        <default class="v0/hitch_point">
          <site rgba="0.1 0.1 1 1"/>
        </default>
      </default>
      <default class="v0/brake">
        <general ctrlrange="0 1" ctrllimited="true" forcelimited="true" dyntype="filterexact" dynprm="0.1"/>
        <default class="v0/brake_front">
          <general forcerange="-1000 1000" gaintype="affine" gainprm="0 0 -2500"/>
        </default>
      </default>
    </default>
    <default class="v1/main">
      <default class="v1/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="v1/tyre">
          <geom type="cylinder" rgba="0.08 0.08 0.08 1"/>
        </default>
        <default class="v1/hub">
          <geom type="cylinder" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v1/spoke">
          <geom type="box" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v1/drawbar">
          <geom type="capsule" rgba="0.9 0.78 0.1 1"/>
        </default>
        <default class="v1/bed">
          <geom type="box" rgba="0.3 0.45 0.7 1"/>
        </default>
        <default class="v1/deck">
          <geom type="box" rgba="0.2 0.28 0.45 1"/>
        </default>
        <default class="v1/paint">
          <geom type="box" rgba="0.95 0.65 0.1 1"/>
        </default>
        <default class="v1/trim">
          <geom type="box" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v1/frame">
          <geom type="capsule" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v1/steering_wheel">
          <geom type="cylinder" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v1/seat">
          <geom type="box" rgba="0.05 0.05 0.05 1"/>
        </default>
        <default class="v1/lamp">
          <geom rgba="1 0.95 0.7 1"/>
        </default>
        <default class="v1/beacon">
          <geom rgba="1 0.5 0 1"/>
        </default>
      </default>
      <default class="v1/wheel">
        <geom conaffinity="0" group="3" friction="0.8 0 0" rgba="0.5 0.5 0.5 0.3" density="0"/>
      </default>
      <default class="v1/wheel_spin">
        <joint armature="0.01" damping="0.3" axis="0 1 0"/>
      </default>
      <default class="v1/steer">
        <joint range="-1.09155 1.09155" armature="0.2" limited="true"/>
      </default>
      <default class="v1/hitch">
        <joint range="-1.74533 1.74533" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v1/hitch_pitch">
        <joint range="-0.349066 0.349066" armature="0.5" damping="10" axis="0 1 0" limited="true"/>
      </default>
      <default class="v1/turntable">
        <joint range="-1.39626 1.39626" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v1/axle">
        <site size="0.06 0 0" group="4" rgba="1 0.1 0.1 1"/>
        <default class="v1/hitch_point">
          <site rgba="0.1 0.1 1 1"/>
        </default>
      </default>
      <default class="v1/brake">
        <general ctrlrange="0 1" ctrllimited="true" forcelimited="true" dyntype="filterexact" dynprm="0.1"/>
        <default class="v1/brake_front">
          <general forcerange="-1000 1000" gaintype="affine" gainprm="0 0 -2500"/>
        </default>
      </default>
    </default>
    <default class="v2/main">
      <default class="v2/visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="v2/tyre">
          <geom type="cylinder" rgba="0.08 0.08 0.08 1"/>
        </default>
        <default class="v2/hub">
          <geom type="cylinder" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v2/spoke">
          <geom type="box" rgba="0.75 0.75 0.78 1"/>
        </default>
        <default class="v2/drawbar">
          <geom type="capsule" rgba="0.9 0.78 0.1 1"/>
        </default>
        <default class="v2/bed">
          <geom type="box" rgba="0.3 0.45 0.7 1"/>
        </default>
        <default class="v2/deck">
          <geom type="box" rgba="0.2 0.28 0.45 1"/>
        </default>
        <default class="v2/paint">
          <geom type="box" rgba="0.95 0.65 0.1 1"/>
        </default>
        <default class="v2/trim">
          <geom type="box" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v2/frame">
          <geom type="capsule" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v2/steering_wheel">
          <geom type="cylinder" rgba="0.15 0.15 0.17 1"/>
        </default>
        <default class="v2/seat">
          <geom type="box" rgba="0.05 0.05 0.05 1"/>
        </default>
        <default class="v2/lamp">
          <geom rgba="1 0.95 0.7 1"/>
        </default>
        <default class="v2/beacon">
          <geom rgba="1 0.5 0 1"/>
        </default>
      </default>
      <default class="v2/wheel">
        <geom conaffinity="0" group="3" friction="0.8 0 0" rgba="0.5 0.5 0.5 0.3" density="0"/>
      </default>
      <default class="v2/wheel_spin">
        <joint armature="0.01" damping="0.3" axis="0 1 0"/>
      </default>
      <default class="v2/steer">
        <joint range="-1.09155 1.09155" armature="0.2" limited="true"/>
      </default>
      <default class="v2/hitch">
        <joint range="-1.74533 1.74533" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v2/hitch_pitch">
        <joint range="-0.349066 0.349066" armature="0.5" damping="10" axis="0 1 0" limited="true"/>
      </default>
      <default class="v2/turntable">
        <joint range="-1.39626 1.39626" armature="0.5" damping="10" limited="true"/>
      </default>
      <default class="v2/axle">
        <site size="0.06 0 0" group="4" rgba="1 0.1 0.1 1"/>
        <default class="v2/hitch_point">
          <site rgba="0.1 0.1 1 1"/>
        </default>
      </default>
      <default class="v2/brake">
        <general ctrlrange="0 1" ctrllimited="true" forcelimited="true" dyntype="filterexact" dynprm="0.1"/>
        <default class="v2/brake_front">
          <general forcerange="-1000 1000" gaintype="affine" gainprm="0 0 -2500"/>
        </default>
      </default>
    </default>
  </default>

  <asset>
    <texture type="2d" colorspace="auto" name="grid" builtin="checker" rgb1="0.42 0.42 0.42" rgb2="0.36 0.36 0.36" width="512" height="512"/>
    <material name="apron" texture="grid" texrepeat="0.5 0.5" texuniform="true"/>
  </asset>

  <worldbody>
    <geom name="ground" class="ground" size="36.6 34.5 0.1" pos="-2.8 0 0" material="apron"/>
    <camera name="overview" quat="0.965926 0.258819 0 0" pos="-2.8 -7.18229 12.4401"/>
    <light name="sun" castshadow="false" pos="-2.8 0 50" dir="0.276172 0.276172 -0.920575" ambient="0.3 0.3 0.3" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="v0/tractor" pos="0 -3.5 0.25">
      <inertial pos="0.8 0 0.3" mass="2380" diaginertia="723.917 2003.17 2056.72"/>
      <joint name="v0/tractor/root" type="free"/>
      <geom name="v0/tractor/frame" class="v0/trim" size="1.45 0.455 0.15" pos="0.9 0 0.02"/>
      <geom name="v0/tractor/deck" class="v0/paint" size="1.45 0.7 0.05" pos="0.9 0 0.32"/>
      <geom name="v0/tractor/hood" class="v0/paint" size="0.6525 0.65 0.215" pos="1.6975 0 0.585"/>
      <geom name="v0/tractor/bumper_front" class="v0/trim" size="0.04 0.7 0.125" pos="2.39 0 0.075"/>
      <geom name="v0/tractor/bumper_rear" class="v0/trim" size="0.04 0.7 0.125" pos="-0.59 0 0.075"/>
      <geom name="v0/tractor/lamp_left" class="v0/lamp" size="0.07" pos="2.35 0.5 0.62"/>
      <geom name="v0/tractor/lamp_right" class="v0/lamp" size="0.07" pos="2.35 -0.5 0.62"/>
      <geom name="v0/tractor/seat_post" class="v0/trim" size="0.15 0.2 0.1" pos="0.1 0 0.47"/>
      <geom name="v0/tractor/seat" class="v0/seat" size="0.25 0.28 0.05" pos="0.1 0 0.62"/>
      <geom name="v0/tractor/seat_back" class="v0/seat" size="0.04 0.28 0.25" pos="-0.16 0 0.92"/>
      <geom name="v0/tractor/steering_column" class="v0/frame" size="0.03 0.195256" pos="0.945 0 0.895" quat="0.424155 0 0.905589 0"/>
      <geom name="v0/tractor/steering_wheel" class="v0/steering_wheel" size="0.18 0.015" pos="0.795 0 1.02" quat="0.953717 0 -0.300706 0"/>
      <geom name="v0/tractor/roll_bar_left" class="v0/frame" size="0.04 0.615" pos="-0.43 0.6 0.985" quat="0 1 0 0"/>
      <geom name="v0/tractor/roll_bar_right" class="v0/frame" size="0.04 0.615" pos="-0.43 -0.6 0.985" quat="0 1 0 0"/>
      <geom name="v0/tractor/roll_bar_top" class="v0/frame" size="0.04 0.6" pos="-0.43 0 1.6" quat="0.707107 0.707107 0 0"/>
      <geom name="v0/tractor/beacon" class="v0/beacon" size="0.08" pos="-0.43 0 1.7"/>
      <site name="v0/axle0" class="v0/axle" pos="1.8 0 0"/>
      <site name="v0/axle1" class="v0/axle"/>
      <site name="v0/tractor/hitch" class="v0/hitch_point"/>
      <camera name="v0/track" quat="0.939693 0.34202 0 0" pos="-2.675 -7.59425 8.80048" mode="trackcom"/>
      <body name="v0/tractor/knuckle_left" pos="1.8 0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v0/tractor/knuckle_left" class="v0/steer"/>
        <body name="v0/tractor/wheel_front_left">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v0/tractor/wheel_front_left" class="v0/wheel_spin"/>
          <geom name="v0/tractor/wheel_front_left/contact" class="v0/wheel" size="0.25"/>
          <geom name="v0/tractor/wheel_front_left/tyre" class="v0/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/tractor/wheel_front_left/hub" class="v0/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/tractor/wheel_front_left/spoke" class="v0/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
        </body>
      </body>
      <body name="v0/tractor/knuckle_right" pos="1.8 -0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v0/tractor/knuckle_right" class="v0/steer"/>
        <body name="v0/tractor/wheel_front_right">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v0/tractor/wheel_front_right" class="v0/wheel_spin"/>
          <geom name="v0/tractor/wheel_front_right/contact" class="v0/wheel" size="0.25"/>
          <geom name="v0/tractor/wheel_front_right/tyre" class="v0/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/tractor/wheel_front_right/hub" class="v0/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/tractor/wheel_front_right/spoke" class="v0/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
        </body>
      </body>
      <body name="v0/tractor/wheel_rear_left" pos="0 0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v0/tractor/wheel_rear_left" class="v0/wheel_spin"/>
        <geom name="v0/tractor/wheel_rear_left/contact" class="v0/wheel" size="0.25"/>
        <geom name="v0/tractor/wheel_rear_left/tyre" class="v0/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v0/tractor/wheel_rear_left/hub" class="v0/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v0/tractor/wheel_rear_left/spoke" class="v0/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
      </body>
      <body name="v0/tractor/wheel_rear_right" pos="0 -0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v0/tractor/wheel_rear_right" class="v0/wheel_spin"/>
        <geom name="v0/tractor/wheel_rear_right/contact" class="v0/wheel" size="0.25"/>
        <geom name="v0/tractor/wheel_rear_right/tyre" class="v0/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v0/tractor/wheel_rear_right/hub" class="v0/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v0/tractor/wheel_rear_right/spoke" class="v0/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
      </body>
      <body name="v0/cart0/drawbar">
        <inertial pos="-1.04 0 -0.04" mass="90" diaginertia="11.1 12.975 23.475"/>
        <joint name="v0/cart0/hitch" class="v0/hitch"/>
        <joint name="v0/cart0/hitch_pitch" class="v0/hitch_pitch"/>
        <geom name="v0/cart0/drawbar_bar" class="v0/drawbar" size="0.05 0.125092" pos="-0.125 0 -0.00480769" quat="0.720567 0 0.693385 0"/>
        <geom name="v0/cart0/drawbar_left" class="v0/drawbar" size="0.035 0.577609" pos="-0.775 0.24 -0.0298077" quat="0.71936 0.288802 0.631755 0"/>
        <geom name="v0/cart0/drawbar_right" class="v0/drawbar" size="0.035 0.577609" pos="-0.775 -0.24 -0.0298077" quat="0.71936 -0.288802 0.631755 0"/>
        <geom name="v0/cart0/dolly_beam" class="v0/drawbar" size="0.04 0.6" pos="-1.3 0 -0.05" quat="0.707107 0.707107 0 0"/>
        <site name="v0/axle2" class="v0/axle" pos="-1.3 0 -0.05"/>
        <body name="v0/cart0/dolly_wheel_left" pos="-1.3 0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v0/cart0/dolly_wheel_left" class="v0/wheel_spin"/>
          <geom name="v0/cart0/dolly_wheel_left/contact" class="v0/wheel" size="0.2"/>
          <geom name="v0/cart0/dolly_wheel_left/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/cart0/dolly_wheel_left/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/cart0/dolly_wheel_left/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
        </body>
        <body name="v0/cart0/dolly_wheel_right" pos="-1.3 -0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v0/cart0/dolly_wheel_right" class="v0/wheel_spin"/>
          <geom name="v0/cart0/dolly_wheel_right/contact" class="v0/wheel" size="0.2"/>
          <geom name="v0/cart0/dolly_wheel_right/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/cart0/dolly_wheel_right/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v0/cart0/dolly_wheel_right/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
        </body>
        <body name="v0/cart0/body" pos="-1.3 0 -0.05">
          <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
          <joint name="v0/cart0/turntable" class="v0/turntable"/>
          <geom name="v0/cart0/deck" class="v0/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
          <geom name="v0/cart0/bed" class="v0/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
          <site name="v0/axle3" class="v0/axle" pos="-2.4 0 0"/>
          <site name="v0/cart0/rear_hitch" class="v0/hitch_point" pos="-2.4 0 0"/>
          <body name="v0/cart0/wheel_left" pos="-2.4 0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v0/cart0/wheel_left" class="v0/wheel_spin"/>
            <geom name="v0/cart0/wheel_left/contact" class="v0/wheel" size="0.2"/>
            <geom name="v0/cart0/wheel_left/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v0/cart0/wheel_left/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v0/cart0/wheel_left/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
          </body>
          <body name="v0/cart0/wheel_right" pos="-2.4 -0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v0/cart0/wheel_right" class="v0/wheel_spin"/>
            <geom name="v0/cart0/wheel_right/contact" class="v0/wheel" size="0.2"/>
            <geom name="v0/cart0/wheel_right/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v0/cart0/wheel_right/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v0/cart0/wheel_right/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
          </body>
          <body name="v0/cart1/drawbar" pos="-2.4 0 0">
            <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
            <joint name="v0/cart1/hitch" class="v0/hitch"/>
            <joint name="v0/cart1/hitch_pitch" class="v0/hitch_pitch"/>
            <geom name="v0/cart1/drawbar_bar" class="v0/drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
            <geom name="v0/cart1/drawbar_left" class="v0/drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
            <geom name="v0/cart1/drawbar_right" class="v0/drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
            <geom name="v0/cart1/dolly_beam" class="v0/drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
            <site name="v0/axle4" class="v0/axle" pos="-1.3 0 0"/>
            <body name="v0/cart1/dolly_wheel_left" pos="-1.3 0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v0/cart1/dolly_wheel_left" class="v0/wheel_spin"/>
              <geom name="v0/cart1/dolly_wheel_left/contact" class="v0/wheel" size="0.2"/>
              <geom name="v0/cart1/dolly_wheel_left/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v0/cart1/dolly_wheel_left/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v0/cart1/dolly_wheel_left/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
            </body>
            <body name="v0/cart1/dolly_wheel_right" pos="-1.3 -0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v0/cart1/dolly_wheel_right" class="v0/wheel_spin"/>
              <geom name="v0/cart1/dolly_wheel_right/contact" class="v0/wheel" size="0.2"/>
              <geom name="v0/cart1/dolly_wheel_right/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v0/cart1/dolly_wheel_right/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v0/cart1/dolly_wheel_right/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
            </body>
            <body name="v0/cart1/body" pos="-1.3 0 0">
              <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
              <joint name="v0/cart1/turntable" class="v0/turntable"/>
              <geom name="v0/cart1/deck" class="v0/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
              <geom name="v0/cart1/bed" class="v0/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
              <site name="v0/axle5" class="v0/axle" pos="-2.4 0 0"/>
              <site name="v0/cart1/rear_hitch" class="v0/hitch_point" pos="-2.4 0 0"/>
              <body name="v0/cart1/wheel_left" pos="-2.4 0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v0/cart1/wheel_left" class="v0/wheel_spin"/>
                <geom name="v0/cart1/wheel_left/contact" class="v0/wheel" size="0.2"/>
                <geom name="v0/cart1/wheel_left/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v0/cart1/wheel_left/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v0/cart1/wheel_left/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
              </body>
              <body name="v0/cart1/wheel_right" pos="-2.4 -0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v0/cart1/wheel_right" class="v0/wheel_spin"/>
                <geom name="v0/cart1/wheel_right/contact" class="v0/wheel" size="0.2"/>
                <geom name="v0/cart1/wheel_right/tyre" class="v0/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v0/cart1/wheel_right/hub" class="v0/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v0/cart1/wheel_right/spoke" class="v0/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="v1/tractor" pos="0 0 0.25">
      <inertial pos="0.8 0 0.3" mass="2380" diaginertia="723.917 2003.17 2056.72"/>
      <joint name="v1/tractor/root" type="free"/>
      <geom name="v1/tractor/frame" class="v1/trim" size="1.45 0.455 0.15" pos="0.9 0 0.02"/>
      <geom name="v1/tractor/deck" class="v1/paint" size="1.45 0.7 0.05" pos="0.9 0 0.32"/>
      <geom name="v1/tractor/hood" class="v1/paint" size="0.6525 0.65 0.215" pos="1.6975 0 0.585"/>
      <geom name="v1/tractor/bumper_front" class="v1/trim" size="0.04 0.7 0.125" pos="2.39 0 0.075"/>
      <geom name="v1/tractor/bumper_rear" class="v1/trim" size="0.04 0.7 0.125" pos="-0.59 0 0.075"/>
      <geom name="v1/tractor/lamp_left" class="v1/lamp" size="0.07" pos="2.35 0.5 0.62"/>
      <geom name="v1/tractor/lamp_right" class="v1/lamp" size="0.07" pos="2.35 -0.5 0.62"/>
      <geom name="v1/tractor/seat_post" class="v1/trim" size="0.15 0.2 0.1" pos="0.1 0 0.47"/>
      <geom name="v1/tractor/seat" class="v1/seat" size="0.25 0.28 0.05" pos="0.1 0 0.62"/>
      <geom name="v1/tractor/seat_back" class="v1/seat" size="0.04 0.28 0.25" pos="-0.16 0 0.92"/>
      <geom name="v1/tractor/steering_column" class="v1/frame" size="0.03 0.195256" pos="0.945 0 0.895" quat="0.424155 0 0.905589 0"/>
      <geom name="v1/tractor/steering_wheel" class="v1/steering_wheel" size="0.18 0.015" pos="0.795 0 1.02" quat="0.953717 0 -0.300706 0"/>
      <geom name="v1/tractor/roll_bar_left" class="v1/frame" size="0.04 0.615" pos="-0.43 0.6 0.985" quat="0 1 0 0"/>
      <geom name="v1/tractor/roll_bar_right" class="v1/frame" size="0.04 0.615" pos="-0.43 -0.6 0.985" quat="0 1 0 0"/>
      <geom name="v1/tractor/roll_bar_top" class="v1/frame" size="0.04 0.6" pos="-0.43 0 1.6" quat="0.707107 0.707107 0 0"/>
      <geom name="v1/tractor/beacon" class="v1/beacon" size="0.08" pos="-0.43 0 1.7"/>
      <site name="v1/axle0" class="v1/axle" pos="1.8 0 0"/>
      <site name="v1/axle1" class="v1/axle"/>
      <site name="v1/tractor/hitch" class="v1/hitch_point"/>
      <camera name="v1/track" quat="0.939693 0.34202 0 0" pos="-2.675 -7.59425 8.80048" mode="trackcom"/>
      <body name="v1/tractor/knuckle_left" pos="1.8 0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v1/tractor/knuckle_left" class="v1/steer"/>
        <body name="v1/tractor/wheel_front_left">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v1/tractor/wheel_front_left" class="v1/wheel_spin"/>
          <geom name="v1/tractor/wheel_front_left/contact" class="v1/wheel" size="0.25"/>
          <geom name="v1/tractor/wheel_front_left/tyre" class="v1/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/tractor/wheel_front_left/hub" class="v1/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/tractor/wheel_front_left/spoke" class="v1/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
        </body>
      </body>
      <body name="v1/tractor/knuckle_right" pos="1.8 -0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v1/tractor/knuckle_right" class="v1/steer"/>
        <body name="v1/tractor/wheel_front_right">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v1/tractor/wheel_front_right" class="v1/wheel_spin"/>
          <geom name="v1/tractor/wheel_front_right/contact" class="v1/wheel" size="0.25"/>
          <geom name="v1/tractor/wheel_front_right/tyre" class="v1/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/tractor/wheel_front_right/hub" class="v1/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/tractor/wheel_front_right/spoke" class="v1/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
        </body>
      </body>
      <body name="v1/tractor/wheel_rear_left" pos="0 0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v1/tractor/wheel_rear_left" class="v1/wheel_spin"/>
        <geom name="v1/tractor/wheel_rear_left/contact" class="v1/wheel" size="0.25"/>
        <geom name="v1/tractor/wheel_rear_left/tyre" class="v1/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v1/tractor/wheel_rear_left/hub" class="v1/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v1/tractor/wheel_rear_left/spoke" class="v1/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
      </body>
      <body name="v1/tractor/wheel_rear_right" pos="0 -0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v1/tractor/wheel_rear_right" class="v1/wheel_spin"/>
        <geom name="v1/tractor/wheel_rear_right/contact" class="v1/wheel" size="0.25"/>
        <geom name="v1/tractor/wheel_rear_right/tyre" class="v1/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v1/tractor/wheel_rear_right/hub" class="v1/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v1/tractor/wheel_rear_right/spoke" class="v1/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
      </body>
      <body name="v1/cart0/drawbar">
        <inertial pos="-1.04 0 -0.04" mass="90" diaginertia="11.1 12.975 23.475"/>
        <joint name="v1/cart0/hitch" class="v1/hitch"/>
        <joint name="v1/cart0/hitch_pitch" class="v1/hitch_pitch"/>
        <geom name="v1/cart0/drawbar_bar" class="v1/drawbar" size="0.05 0.125092" pos="-0.125 0 -0.00480769" quat="0.720567 0 0.693385 0"/>
        <geom name="v1/cart0/drawbar_left" class="v1/drawbar" size="0.035 0.577609" pos="-0.775 0.24 -0.0298077" quat="0.71936 0.288802 0.631755 0"/>
        <geom name="v1/cart0/drawbar_right" class="v1/drawbar" size="0.035 0.577609" pos="-0.775 -0.24 -0.0298077" quat="0.71936 -0.288802 0.631755 0"/>
        <geom name="v1/cart0/dolly_beam" class="v1/drawbar" size="0.04 0.6" pos="-1.3 0 -0.05" quat="0.707107 0.707107 0 0"/>
        <site name="v1/axle2" class="v1/axle" pos="-1.3 0 -0.05"/>
        <body name="v1/cart0/dolly_wheel_left" pos="-1.3 0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v1/cart0/dolly_wheel_left" class="v1/wheel_spin"/>
          <geom name="v1/cart0/dolly_wheel_left/contact" class="v1/wheel" size="0.2"/>
          <geom name="v1/cart0/dolly_wheel_left/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/cart0/dolly_wheel_left/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/cart0/dolly_wheel_left/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
        </body>
        <body name="v1/cart0/dolly_wheel_right" pos="-1.3 -0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v1/cart0/dolly_wheel_right" class="v1/wheel_spin"/>
          <geom name="v1/cart0/dolly_wheel_right/contact" class="v1/wheel" size="0.2"/>
          <geom name="v1/cart0/dolly_wheel_right/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/cart0/dolly_wheel_right/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v1/cart0/dolly_wheel_right/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
        </body>
        <body name="v1/cart0/body" pos="-1.3 0 -0.05">
          <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
          <joint name="v1/cart0/turntable" class="v1/turntable"/>
          <geom name="v1/cart0/deck" class="v1/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
          <geom name="v1/cart0/bed" class="v1/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
          <site name="v1/axle3" class="v1/axle" pos="-2.4 0 0"/>
          <site name="v1/cart0/rear_hitch" class="v1/hitch_point" pos="-2.4 0 0"/>
          <body name="v1/cart0/wheel_left" pos="-2.4 0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v1/cart0/wheel_left" class="v1/wheel_spin"/>
            <geom name="v1/cart0/wheel_left/contact" class="v1/wheel" size="0.2"/>
            <geom name="v1/cart0/wheel_left/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v1/cart0/wheel_left/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v1/cart0/wheel_left/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
          </body>
          <body name="v1/cart0/wheel_right" pos="-2.4 -0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v1/cart0/wheel_right" class="v1/wheel_spin"/>
            <geom name="v1/cart0/wheel_right/contact" class="v1/wheel" size="0.2"/>
            <geom name="v1/cart0/wheel_right/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v1/cart0/wheel_right/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v1/cart0/wheel_right/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
          </body>
          <body name="v1/cart1/drawbar" pos="-2.4 0 0">
            <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
            <joint name="v1/cart1/hitch" class="v1/hitch"/>
            <joint name="v1/cart1/hitch_pitch" class="v1/hitch_pitch"/>
            <geom name="v1/cart1/drawbar_bar" class="v1/drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
            <geom name="v1/cart1/drawbar_left" class="v1/drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
            <geom name="v1/cart1/drawbar_right" class="v1/drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
            <geom name="v1/cart1/dolly_beam" class="v1/drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
            <site name="v1/axle4" class="v1/axle" pos="-1.3 0 0"/>
            <body name="v1/cart1/dolly_wheel_left" pos="-1.3 0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v1/cart1/dolly_wheel_left" class="v1/wheel_spin"/>
              <geom name="v1/cart1/dolly_wheel_left/contact" class="v1/wheel" size="0.2"/>
              <geom name="v1/cart1/dolly_wheel_left/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v1/cart1/dolly_wheel_left/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v1/cart1/dolly_wheel_left/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
            </body>
            <body name="v1/cart1/dolly_wheel_right" pos="-1.3 -0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v1/cart1/dolly_wheel_right" class="v1/wheel_spin"/>
              <geom name="v1/cart1/dolly_wheel_right/contact" class="v1/wheel" size="0.2"/>
              <geom name="v1/cart1/dolly_wheel_right/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v1/cart1/dolly_wheel_right/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v1/cart1/dolly_wheel_right/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
            </body>
            <body name="v1/cart1/body" pos="-1.3 0 0">
              <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
              <joint name="v1/cart1/turntable" class="v1/turntable"/>
              <geom name="v1/cart1/deck" class="v1/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
              <geom name="v1/cart1/bed" class="v1/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
              <site name="v1/axle5" class="v1/axle" pos="-2.4 0 0"/>
              <site name="v1/cart1/rear_hitch" class="v1/hitch_point" pos="-2.4 0 0"/>
              <body name="v1/cart1/wheel_left" pos="-2.4 0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v1/cart1/wheel_left" class="v1/wheel_spin"/>
                <geom name="v1/cart1/wheel_left/contact" class="v1/wheel" size="0.2"/>
                <geom name="v1/cart1/wheel_left/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v1/cart1/wheel_left/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v1/cart1/wheel_left/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
              </body>
              <body name="v1/cart1/wheel_right" pos="-2.4 -0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v1/cart1/wheel_right" class="v1/wheel_spin"/>
                <geom name="v1/cart1/wheel_right/contact" class="v1/wheel" size="0.2"/>
                <geom name="v1/cart1/wheel_right/tyre" class="v1/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v1/cart1/wheel_right/hub" class="v1/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v1/cart1/wheel_right/spoke" class="v1/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="v2/tractor" pos="0 3.5 0.25">
      <inertial pos="0.8 0 0.3" mass="2380" diaginertia="723.917 2003.17 2056.72"/>
      <joint name="v2/tractor/root" type="free"/>
      <geom name="v2/tractor/frame" class="v2/trim" size="1.45 0.455 0.15" pos="0.9 0 0.02"/>
      <geom name="v2/tractor/deck" class="v2/paint" size="1.45 0.7 0.05" pos="0.9 0 0.32"/>
      <geom name="v2/tractor/hood" class="v2/paint" size="0.6525 0.65 0.215" pos="1.6975 0 0.585"/>
      <geom name="v2/tractor/bumper_front" class="v2/trim" size="0.04 0.7 0.125" pos="2.39 0 0.075"/>
      <geom name="v2/tractor/bumper_rear" class="v2/trim" size="0.04 0.7 0.125" pos="-0.59 0 0.075"/>
      <geom name="v2/tractor/lamp_left" class="v2/lamp" size="0.07" pos="2.35 0.5 0.62"/>
      <geom name="v2/tractor/lamp_right" class="v2/lamp" size="0.07" pos="2.35 -0.5 0.62"/>
      <geom name="v2/tractor/seat_post" class="v2/trim" size="0.15 0.2 0.1" pos="0.1 0 0.47"/>
      <geom name="v2/tractor/seat" class="v2/seat" size="0.25 0.28 0.05" pos="0.1 0 0.62"/>
      <geom name="v2/tractor/seat_back" class="v2/seat" size="0.04 0.28 0.25" pos="-0.16 0 0.92"/>
      <geom name="v2/tractor/steering_column" class="v2/frame" size="0.03 0.195256" pos="0.945 0 0.895" quat="0.424155 0 0.905589 0"/>
      <geom name="v2/tractor/steering_wheel" class="v2/steering_wheel" size="0.18 0.015" pos="0.795 0 1.02" quat="0.953717 0 -0.300706 0"/>
      <geom name="v2/tractor/roll_bar_left" class="v2/frame" size="0.04 0.615" pos="-0.43 0.6 0.985" quat="0 1 0 0"/>
      <geom name="v2/tractor/roll_bar_right" class="v2/frame" size="0.04 0.615" pos="-0.43 -0.6 0.985" quat="0 1 0 0"/>
      <geom name="v2/tractor/roll_bar_top" class="v2/frame" size="0.04 0.6" pos="-0.43 0 1.6" quat="0.707107 0.707107 0 0"/>
      <geom name="v2/tractor/beacon" class="v2/beacon" size="0.08" pos="-0.43 0 1.7"/>
      <site name="v2/axle0" class="v2/axle" pos="1.8 0 0"/>
      <site name="v2/axle1" class="v2/axle"/>
      <site name="v2/tractor/hitch" class="v2/hitch_point"/>
      <camera name="v2/track" quat="0.939693 0.34202 0 0" pos="-2.675 -7.59425 8.80048" mode="trackcom"/>
      <body name="v2/tractor/knuckle_left" pos="1.8 0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v2/tractor/knuckle_left" class="v2/steer"/>
        <body name="v2/tractor/wheel_front_left">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v2/tractor/wheel_front_left" class="v2/wheel_spin"/>
          <geom name="v2/tractor/wheel_front_left/contact" class="v2/wheel" size="0.25"/>
          <geom name="v2/tractor/wheel_front_left/tyre" class="v2/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/tractor/wheel_front_left/hub" class="v2/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/tractor/wheel_front_left/spoke" class="v2/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
        </body>
      </body>
      <body name="v2/tractor/knuckle_right" pos="1.8 -0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="v2/tractor/knuckle_right" class="v2/steer"/>
        <body name="v2/tractor/wheel_front_right">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="v2/tractor/wheel_front_right" class="v2/wheel_spin"/>
          <geom name="v2/tractor/wheel_front_right/contact" class="v2/wheel" size="0.25"/>
          <geom name="v2/tractor/wheel_front_right/tyre" class="v2/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/tractor/wheel_front_right/hub" class="v2/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/tractor/wheel_front_right/spoke" class="v2/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
        </body>
      </body>
      <body name="v2/tractor/wheel_rear_left" pos="0 0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v2/tractor/wheel_rear_left" class="v2/wheel_spin"/>
        <geom name="v2/tractor/wheel_rear_left/contact" class="v2/wheel" size="0.25"/>
        <geom name="v2/tractor/wheel_rear_left/tyre" class="v2/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v2/tractor/wheel_rear_left/hub" class="v2/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v2/tractor/wheel_rear_left/spoke" class="v2/spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
      </body>
      <body name="v2/tractor/wheel_rear_right" pos="0 -0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="v2/tractor/wheel_rear_right" class="v2/wheel_spin"/>
        <geom name="v2/tractor/wheel_rear_right/contact" class="v2/wheel" size="0.25"/>
        <geom name="v2/tractor/wheel_rear_right/tyre" class="v2/tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="v2/tractor/wheel_rear_right/hub" class="v2/hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="v2/tractor/wheel_rear_right/spoke" class="v2/spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
      </body>
      <body name="v2/cart0/drawbar">
        <inertial pos="-1.04 0 -0.04" mass="90" diaginertia="11.1 12.975 23.475"/>
        <joint name="v2/cart0/hitch" class="v2/hitch"/>
        <joint name="v2/cart0/hitch_pitch" class="v2/hitch_pitch"/>
        <geom name="v2/cart0/drawbar_bar" class="v2/drawbar" size="0.05 0.125092" pos="-0.125 0 -0.00480769" quat="0.720567 0 0.693385 0"/>
        <geom name="v2/cart0/drawbar_left" class="v2/drawbar" size="0.035 0.577609" pos="-0.775 0.24 -0.0298077" quat="0.71936 0.288802 0.631755 0"/>
        <geom name="v2/cart0/drawbar_right" class="v2/drawbar" size="0.035 0.577609" pos="-0.775 -0.24 -0.0298077" quat="0.71936 -0.288802 0.631755 0"/>
        <geom name="v2/cart0/dolly_beam" class="v2/drawbar" size="0.04 0.6" pos="-1.3 0 -0.05" quat="0.707107 0.707107 0 0"/>
        <site name="v2/axle2" class="v2/axle" pos="-1.3 0 -0.05"/>
        <body name="v2/cart0/dolly_wheel_left" pos="-1.3 0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v2/cart0/dolly_wheel_left" class="v2/wheel_spin"/>
          <geom name="v2/cart0/dolly_wheel_left/contact" class="v2/wheel" size="0.2"/>
          <geom name="v2/cart0/dolly_wheel_left/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/cart0/dolly_wheel_left/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/cart0/dolly_wheel_left/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
        </body>
        <body name="v2/cart0/dolly_wheel_right" pos="-1.3 -0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="v2/cart0/dolly_wheel_right" class="v2/wheel_spin"/>
          <geom name="v2/cart0/dolly_wheel_right/contact" class="v2/wheel" size="0.2"/>
          <geom name="v2/cart0/dolly_wheel_right/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/cart0/dolly_wheel_right/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="v2/cart0/dolly_wheel_right/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
        </body>
        <body name="v2/cart0/body" pos="-1.3 0 -0.05">
          <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
          <joint name="v2/cart0/turntable" class="v2/turntable"/>
          <geom name="v2/cart0/deck" class="v2/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
          <geom name="v2/cart0/bed" class="v2/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
          <site name="v2/axle3" class="v2/axle" pos="-2.4 0 0"/>
          <site name="v2/cart0/rear_hitch" class="v2/hitch_point" pos="-2.4 0 0"/>
          <body name="v2/cart0/wheel_left" pos="-2.4 0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v2/cart0/wheel_left" class="v2/wheel_spin"/>
            <geom name="v2/cart0/wheel_left/contact" class="v2/wheel" size="0.2"/>
            <geom name="v2/cart0/wheel_left/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v2/cart0/wheel_left/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v2/cart0/wheel_left/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
          </body>
          <body name="v2/cart0/wheel_right" pos="-2.4 -0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="v2/cart0/wheel_right" class="v2/wheel_spin"/>
            <geom name="v2/cart0/wheel_right/contact" class="v2/wheel" size="0.2"/>
            <geom name="v2/cart0/wheel_right/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="v2/cart0/wheel_right/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="v2/cart0/wheel_right/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
          </body>
          <body name="v2/cart1/drawbar" pos="-2.4 0 0">
            <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
            <joint name="v2/cart1/hitch" class="v2/hitch"/>
            <joint name="v2/cart1/hitch_pitch" class="v2/hitch_pitch"/>
            <geom name="v2/cart1/drawbar_bar" class="v2/drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
            <geom name="v2/cart1/drawbar_left" class="v2/drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
            <geom name="v2/cart1/drawbar_right" class="v2/drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
            <geom name="v2/cart1/dolly_beam" class="v2/drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
            <site name="v2/axle4" class="v2/axle" pos="-1.3 0 0"/>
            <body name="v2/cart1/dolly_wheel_left" pos="-1.3 0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v2/cart1/dolly_wheel_left" class="v2/wheel_spin"/>
              <geom name="v2/cart1/dolly_wheel_left/contact" class="v2/wheel" size="0.2"/>
              <geom name="v2/cart1/dolly_wheel_left/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v2/cart1/dolly_wheel_left/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v2/cart1/dolly_wheel_left/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
            </body>
            <body name="v2/cart1/dolly_wheel_right" pos="-1.3 -0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="v2/cart1/dolly_wheel_right" class="v2/wheel_spin"/>
              <geom name="v2/cart1/dolly_wheel_right/contact" class="v2/wheel" size="0.2"/>
              <geom name="v2/cart1/dolly_wheel_right/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="v2/cart1/dolly_wheel_right/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="v2/cart1/dolly_wheel_right/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
            </body>
            <body name="v2/cart1/body" pos="-1.3 0 0">
              <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
              <joint name="v2/cart1/turntable" class="v2/turntable"/>
              <geom name="v2/cart1/deck" class="v2/deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
              <geom name="v2/cart1/bed" class="v2/bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
              <site name="v2/axle5" class="v2/axle" pos="-2.4 0 0"/>
              <site name="v2/cart1/rear_hitch" class="v2/hitch_point" pos="-2.4 0 0"/>
              <body name="v2/cart1/wheel_left" pos="-2.4 0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v2/cart1/wheel_left" class="v2/wheel_spin"/>
                <geom name="v2/cart1/wheel_left/contact" class="v2/wheel" size="0.2"/>
                <geom name="v2/cart1/wheel_left/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v2/cart1/wheel_left/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v2/cart1/wheel_left/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
              </body>
              <body name="v2/cart1/wheel_right" pos="-2.4 -0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="v2/cart1/wheel_right" class="v2/wheel_spin"/>
                <geom name="v2/cart1/wheel_right/contact" class="v2/wheel" size="0.2"/>
                <geom name="v2/cart1/wheel_right/tyre" class="v2/tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="v2/cart1/wheel_right/hub" class="v2/hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="v2/cart1/wheel_right/spoke" class="v2/spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="v0/differential" springlength="0">
      <joint joint="v0/tractor/wheel_rear_left" coef="0.5"/>
      <joint joint="v0/tractor/wheel_rear_right" coef="0.5"/>
    </fixed>
    <fixed name="v1/differential" springlength="0">
      <joint joint="v1/tractor/wheel_rear_left" coef="0.5"/>
      <joint joint="v1/tractor/wheel_rear_right" coef="0.5"/>
    </fixed>
    <fixed name="v2/differential" springlength="0">
      <joint joint="v2/tractor/wheel_rear_left" coef="0.5"/>
      <joint joint="v2/tractor/wheel_rear_right" coef="0.5"/>
    </fixed>
  </tendon>

  <actuator>
    <general name="v0/drive" tendon="v0/differential" ctrlrange="-4 4" ctrllimited="true" forcelimited="true" forcerange="-8000 8000" gear="0.25" input="vel" biastype="affine" gainprm="19880" biasprm="0 0 -19880"/>
    <general name="v0/steer_left" joint="v0/tractor/knuckle_left" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v0/steer_right" joint="v0/tractor/knuckle_right" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v0/brake_front_left" class="v0/brake_front" joint="v0/tractor/wheel_front_left"/>
    <general name="v0/brake_front_right" class="v0/brake_front" joint="v0/tractor/wheel_front_right"/>
    <general name="v1/drive" tendon="v1/differential" ctrlrange="-4 4" ctrllimited="true" forcelimited="true" forcerange="-8000 8000" gear="0.25" input="vel" biastype="affine" gainprm="19880" biasprm="0 0 -19880"/>
    <general name="v1/steer_left" joint="v1/tractor/knuckle_left" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v1/steer_right" joint="v1/tractor/knuckle_right" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v1/brake_front_left" class="v1/brake_front" joint="v1/tractor/wheel_front_left"/>
    <general name="v1/brake_front_right" class="v1/brake_front" joint="v1/tractor/wheel_front_right"/>
    <general name="v2/drive" tendon="v2/differential" ctrlrange="-4 4" ctrllimited="true" forcelimited="true" forcerange="-8000 8000" gear="0.25" input="vel" biastype="affine" gainprm="19880" biasprm="0 0 -19880"/>
    <general name="v2/steer_left" joint="v2/tractor/knuckle_left" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v2/steer_right" joint="v2/tractor/knuckle_right" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="v2/brake_front_left" class="v2/brake_front" joint="v2/tractor/wheel_front_left"/>
    <general name="v2/brake_front_right" class="v2/brake_front" joint="v2/tractor/wheel_front_right"/>
  </actuator>
</mujoco>
