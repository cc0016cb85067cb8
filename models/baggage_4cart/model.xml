<mujoco model="baggage_4cart">
  <compiler angle="radian"/>

  <option timestep="0.01" integrator="implicitfast" cone="elliptic"/>

  <default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <default class="tyre">
        <geom type="cylinder" rgba="0.08 0.08 0.08 1"/>
      </default>
      <default class="hub">
        <geom type="cylinder" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="spoke">
        <geom type="box" rgba="0.75 0.75 0.78 1"/>
      </default>
      <default class="drawbar">
        <geom type="capsule" rgba="0.9 0.78 0.1 1"/>
      </default>
      <default class="bed">
        <geom type="box" rgba="0.3 0.45 0.7 1"/>
      </default>
      <default class="deck">
        <geom type="box" rgba="0.2 0.28 0.45 1"/>
      </default>
      <default class="paint">
        <geom type="box" rgba="0.95 0.65 0.1 1"/>
      </default>
      <default class="trim">
        <geom type="box" rgba="0.15 0.15 0.17 1"/>
      </default>
      <default class="frame">
        <geom type="capsule" rgba="0.15 0.15 0.17 1"/>
      </default>
      <default class="steering_wheel">
        <geom type="cylinder" rgba="0.15 0.15 0.17 1"/>
      </default>
      <default class="seat">
        <geom type="box" rgba="0.05 0.05 0.05 1"/>
      </default>
      <default class="lamp">
        <geom rgba="1 0.95 0.7 1"/>
      </default>
      <default class="beacon">
        <geom rgba="1 0.5 0 1"/>
      </default>
    </default>
    <default class="wheel">
      <geom conaffinity="0" group="3" friction="0.8 0 0" rgba="0.5 0.5 0.5 0.3" density="0"/>
    </default>
    <default class="wheel_spin">
      <joint armature="0.01" damping="0.3" axis="0 1 0"/>
    </default>
    <default class="steer">
      <joint range="-1.09155 1.09155" armature="0.2" limited="true"/>
    </default>
    <default class="hitch">
      <joint range="-1.74533 1.74533" armature="0.5" damping="10" limited="true"/>
    </default>
    <default class="hitch_pitch">
      <joint range="-0.349066 0.349066" armature="0.5" damping="10" axis="0 1 0" limited="true"/>
    </default>
    <default class="turntable">
      <joint range="-1.39626 1.39626" armature="0.5" damping="10" limited="true"/>
    </default>
    <default class="axle">
      <site size="0.06 0 0" group="4" rgba="1 0.1 0.1 1"/>
      <default class="hitch_point">
        <site rgba="0.1 0.1 1 1"/>
      </default>
    </default>
    <default class="brake">
      <general ctrlrange="0 1" ctrllimited="true" forcelimited="true" dyntype="filterexact" dynprm="0.1"/>
      <default class="brake_front">
        <general forcerange="-1000 1000" gaintype="affine" gainprm="0 0 -2500"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="tractor" pos="0 0 0.25">
      <inertial pos="0.8 0 0.3" mass="2380" diaginertia="723.917 2003.17 2056.72"/>
      <joint name="tractor/root" type="free"/>
      <geom name="tractor/frame" class="trim" size="1.45 0.455 0.15" pos="0.9 0 0.02"/>
      <geom name="tractor/deck" class="paint" size="1.45 0.7 0.05" pos="0.9 0 0.32"/>
      <geom name="tractor/hood" class="paint" size="0.6525 0.65 0.215" pos="1.6975 0 0.585"/>
      <geom name="tractor/bumper_front" class="trim" size="0.04 0.7 0.125" pos="2.39 0 0.075"/>
      <geom name="tractor/bumper_rear" class="trim" size="0.04 0.7 0.125" pos="-0.59 0 0.075"/>
      <geom name="tractor/lamp_left" class="lamp" size="0.07" pos="2.35 0.5 0.62"/>
      <geom name="tractor/lamp_right" class="lamp" size="0.07" pos="2.35 -0.5 0.62"/>
      <geom name="tractor/seat_post" class="trim" size="0.15 0.2 0.1" pos="0.1 0 0.47"/>
      <geom name="tractor/seat" class="seat" size="0.25 0.28 0.05" pos="0.1 0 0.62"/>
      <geom name="tractor/seat_back" class="seat" size="0.04 0.28 0.25" pos="-0.16 0 0.92"/>
      <geom name="tractor/steering_column" class="frame" size="0.03 0.195256" pos="0.945 0 0.895" quat="0.424155 0 0.905589 0"/>
      <geom name="tractor/steering_wheel" class="steering_wheel" size="0.18 0.015" pos="0.795 0 1.02" quat="0.953717 0 -0.300706 0"/>
      <geom name="tractor/roll_bar_left" class="frame" size="0.04 0.615" pos="-0.43 0.6 0.985" quat="0 1 0 0"/>
      <geom name="tractor/roll_bar_right" class="frame" size="0.04 0.615" pos="-0.43 -0.6 0.985" quat="0 1 0 0"/>
      <geom name="tractor/roll_bar_top" class="frame" size="0.04 0.6" pos="-0.43 0 1.6" quat="0.707107 0.707107 0 0"/>
      <geom name="tractor/beacon" class="beacon" size="0.08" pos="-0.43 0 1.7"/>
      <site name="axle0" class="axle" pos="1.8 0 0"/>
      <site name="axle1" class="axle"/>
      <site name="tractor/hitch" class="hitch_point"/>
      <camera name="track" quat="0.939693 0.34202 0 0" pos="-6.375 -11.9006 13.9325" mode="trackcom"/>
      <body name="tractor/knuckle_left" pos="1.8 0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="tractor/knuckle_left" class="steer"/>
        <body name="tractor/wheel_front_left">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="tractor/wheel_front_left" class="wheel_spin"/>
          <geom name="tractor/wheel_front_left/contact" class="wheel" size="0.25"/>
          <geom name="tractor/wheel_front_left/tyre" class="tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="tractor/wheel_front_left/hub" class="hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="tractor/wheel_front_left/spoke" class="spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
        </body>
      </body>
      <body name="tractor/knuckle_right" pos="1.8 -0.575 0">
        <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
        <joint name="tractor/knuckle_right" class="steer"/>
        <body name="tractor/wheel_front_right">
          <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
          <joint name="tractor/wheel_front_right" class="wheel_spin"/>
          <geom name="tractor/wheel_front_right/contact" class="wheel" size="0.25"/>
          <geom name="tractor/wheel_front_right/tyre" class="tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
          <geom name="tractor/wheel_front_right/hub" class="hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
          <geom name="tractor/wheel_front_right/spoke" class="spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
        </body>
      </body>
      <body name="tractor/wheel_rear_left" pos="0 0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="tractor/wheel_rear_left" class="wheel_spin"/>
        <geom name="tractor/wheel_rear_left/contact" class="wheel" size="0.25"/>
        <geom name="tractor/wheel_rear_left/tyre" class="tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="tractor/wheel_rear_left/hub" class="hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="tractor/wheel_rear_left/spoke" class="spoke" size="0.125 0.01 0.02" pos="0 0.105 0"/>
      </body>
      <body name="tractor/wheel_rear_right" pos="0 -0.575 0">
        <inertial pos="0 0 0" mass="25" diaginertia="0.458125 0.78125 0.458125"/>
        <joint name="tractor/wheel_rear_right" class="wheel_spin"/>
        <geom name="tractor/wheel_rear_right/contact" class="wheel" size="0.25"/>
        <geom name="tractor/wheel_rear_right/tyre" class="tyre" size="0.25 0.09" quat="0.707107 0.707107 0 0"/>
        <geom name="tractor/wheel_rear_right/hub" class="hub" size="0.1375 0.095" quat="0.707107 0.707107 0 0"/>
        <geom name="tractor/wheel_rear_right/spoke" class="spoke" size="0.125 0.01 0.02" pos="0 -0.105 0"/>
      </body>
      <body name="cart0/drawbar">
        <inertial pos="-1.04 0 -0.04" mass="90" diaginertia="11.1 12.975 23.475"/>
        <joint name="cart0/hitch" class="hitch"/>
        <joint name="cart0/hitch_pitch" class="hitch_pitch"/>
        <geom name="cart0/drawbar_bar" class="drawbar" size="0.05 0.125092" pos="-0.125 0 -0.00480769" quat="0.720567 0 0.693385 0"/>
        <geom name="cart0/drawbar_left" class="drawbar" size="0.035 0.577609" pos="-0.775 0.24 -0.0298077" quat="0.71936 0.288802 0.631755 0"/>
        <geom name="cart0/drawbar_right" class="drawbar" size="0.035 0.577609" pos="-0.775 -0.24 -0.0298077" quat="0.71936 -0.288802 0.631755 0"/>
        <geom name="cart0/dolly_beam" class="drawbar" size="0.04 0.6" pos="-1.3 0 -0.05" quat="0.707107 0.707107 0 0"/>
        <site name="axle2" class="axle" pos="-1.3 0 -0.05"/>
        <body name="cart0/dolly_wheel_left" pos="-1.3 0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="cart0/dolly_wheel_left" class="wheel_spin"/>
          <geom name="cart0/dolly_wheel_left/contact" class="wheel" size="0.2"/>
          <geom name="cart0/dolly_wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="cart0/dolly_wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="cart0/dolly_wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
        </body>
        <body name="cart0/dolly_wheel_right" pos="-1.3 -0.6 -0.05">
          <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
          <joint name="cart0/dolly_wheel_right" class="wheel_spin"/>
          <geom name="cart0/dolly_wheel_right/contact" class="wheel" size="0.2"/>
          <geom name="cart0/dolly_wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
          <geom name="cart0/dolly_wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
          <geom name="cart0/dolly_wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
        </body>
        <body name="cart0/body" pos="-1.3 0 -0.05">
          <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
          <joint name="cart0/turntable" class="turntable"/>
          <geom name="cart0/deck" class="deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
          <geom name="cart0/bed" class="bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
          <site name="axle3" class="axle" pos="-2.4 0 0"/>
          <site name="cart0/rear_hitch" class="hitch_point" pos="-2.4 0 0"/>
          <body name="cart0/wheel_left" pos="-2.4 0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="cart0/wheel_left" class="wheel_spin"/>
            <geom name="cart0/wheel_left/contact" class="wheel" size="0.2"/>
            <geom name="cart0/wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="cart0/wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="cart0/wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
          </body>
          <body name="cart0/wheel_right" pos="-2.4 -0.6 0">
            <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
            <joint name="cart0/wheel_right" class="wheel_spin"/>
            <geom name="cart0/wheel_right/contact" class="wheel" size="0.2"/>
            <geom name="cart0/wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
            <geom name="cart0/wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
            <geom name="cart0/wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
          </body>
          <body name="cart1/drawbar" pos="-2.4 0 0">
            <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
            <joint name="cart1/hitch" class="hitch"/>
            <joint name="cart1/hitch_pitch" class="hitch_pitch"/>
            <geom name="cart1/drawbar_bar" class="drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
            <geom name="cart1/drawbar_left" class="drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
            <geom name="cart1/drawbar_right" class="drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
            <geom name="cart1/dolly_beam" class="drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
            <site name="axle4" class="axle" pos="-1.3 0 0"/>
            <body name="cart1/dolly_wheel_left" pos="-1.3 0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="cart1/dolly_wheel_left" class="wheel_spin"/>
              <geom name="cart1/dolly_wheel_left/contact" class="wheel" size="0.2"/>
              <geom name="cart1/dolly_wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="cart1/dolly_wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="cart1/dolly_wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
            </body>
            <body name="cart1/dolly_wheel_right" pos="-1.3 -0.6 0">
              <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
              <joint name="cart1/dolly_wheel_right" class="wheel_spin"/>
              <geom name="cart1/dolly_wheel_right/contact" class="wheel" size="0.2"/>
              <geom name="cart1/dolly_wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
              <geom name="cart1/dolly_wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
              <geom name="cart1/dolly_wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
            </body>
            <body name="cart1/body" pos="-1.3 0 0">
              <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
              <joint name="cart1/turntable" class="turntable"/>
              <geom name="cart1/deck" class="deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
              <geom name="cart1/bed" class="bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
              <site name="axle5" class="axle" pos="-2.4 0 0"/>
              <site name="cart1/rear_hitch" class="hitch_point" pos="-2.4 0 0"/>
              <body name="cart1/wheel_left" pos="-2.4 0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="cart1/wheel_left" class="wheel_spin"/>
                <geom name="cart1/wheel_left/contact" class="wheel" size="0.2"/>
                <geom name="cart1/wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="cart1/wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="cart1/wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
              </body>
              <body name="cart1/wheel_right" pos="-2.4 -0.6 0">
                <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                <joint name="cart1/wheel_right" class="wheel_spin"/>
                <geom name="cart1/wheel_right/contact" class="wheel" size="0.2"/>
                <geom name="cart1/wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                <geom name="cart1/wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                <geom name="cart1/wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
              </body>
              <body name="cart2/drawbar" pos="-2.4 0 0">
                <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
                <joint name="cart2/hitch" class="hitch"/>
                <joint name="cart2/hitch_pitch" class="hitch_pitch"/>
                <geom name="cart2/drawbar_bar" class="drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
                <geom name="cart2/drawbar_left" class="drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
                <geom name="cart2/drawbar_right" class="drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
                <geom name="cart2/dolly_beam" class="drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
                <site name="axle6" class="axle" pos="-1.3 0 0"/>
                <body name="cart2/dolly_wheel_left" pos="-1.3 0.6 0">
                  <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                  <joint name="cart2/dolly_wheel_left" class="wheel_spin"/>
                  <geom name="cart2/dolly_wheel_left/contact" class="wheel" size="0.2"/>
                  <geom name="cart2/dolly_wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                  <geom name="cart2/dolly_wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                  <geom name="cart2/dolly_wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
                </body>
                <body name="cart2/dolly_wheel_right" pos="-1.3 -0.6 0">
                  <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                  <joint name="cart2/dolly_wheel_right" class="wheel_spin"/>
                  <geom name="cart2/dolly_wheel_right/contact" class="wheel" size="0.2"/>
                  <geom name="cart2/dolly_wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                  <geom name="cart2/dolly_wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                  <geom name="cart2/dolly_wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
                </body>
                <body name="cart2/body" pos="-1.3 0 0">
                  <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
                  <joint name="cart2/turntable" class="turntable"/>
                  <geom name="cart2/deck" class="deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
                  <geom name="cart2/bed" class="bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
                  <site name="axle7" class="axle" pos="-2.4 0 0"/>
                  <site name="cart2/rear_hitch" class="hitch_point" pos="-2.4 0 0"/>
                  <body name="cart2/wheel_left" pos="-2.4 0.6 0">
                    <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                    <joint name="cart2/wheel_left" class="wheel_spin"/>
                    <geom name="cart2/wheel_left/contact" class="wheel" size="0.2"/>
                    <geom name="cart2/wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                    <geom name="cart2/wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                    <geom name="cart2/wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
                  </body>
                  <body name="cart2/wheel_right" pos="-2.4 -0.6 0">
                    <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                    <joint name="cart2/wheel_right" class="wheel_spin"/>
                    <geom name="cart2/wheel_right/contact" class="wheel" size="0.2"/>
                    <geom name="cart2/wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                    <geom name="cart2/wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                    <geom name="cart2/wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
                  </body>
                  <body name="cart3/drawbar" pos="-2.4 0 0">
                    <inertial pos="-1.04 0 0" mass="90" diaginertia="11.1 12.975 23.475"/>
                    <joint name="cart3/hitch" class="hitch"/>
                    <joint name="cart3/hitch_pitch" class="hitch_pitch"/>
                    <geom name="cart3/drawbar_bar" class="drawbar" size="0.05 0.125" pos="-0.125 0 0" quat="0.707107 0 0.707107 0"/>
                    <geom name="cart3/drawbar_left" class="drawbar" size="0.035 0.577256" pos="-0.775 0.24 0" quat="0.707107 0.293987 0.643096 0"/>
                    <geom name="cart3/drawbar_right" class="drawbar" size="0.035 0.577256" pos="-0.775 -0.24 0" quat="0.707107 -0.293987 0.643096 0"/>
                    <geom name="cart3/dolly_beam" class="drawbar" size="0.04 0.6" pos="-1.3 0 0" quat="0.707107 0.707107 0 0"/>
                    <site name="axle8" class="axle" pos="-1.3 0 0"/>
                    <body name="cart3/dolly_wheel_left" pos="-1.3 0.6 0">
                      <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                      <joint name="cart3/dolly_wheel_left" class="wheel_spin"/>
                      <geom name="cart3/dolly_wheel_left/contact" class="wheel" size="0.2"/>
                      <geom name="cart3/dolly_wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                      <geom name="cart3/dolly_wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                      <geom name="cart3/dolly_wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
                    </body>
                    <body name="cart3/dolly_wheel_right" pos="-1.3 -0.6 0">
                      <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                      <joint name="cart3/dolly_wheel_right" class="wheel_spin"/>
                      <geom name="cart3/dolly_wheel_right/contact" class="wheel" size="0.2"/>
                      <geom name="cart3/dolly_wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                      <geom name="cart3/dolly_wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                      <geom name="cart3/dolly_wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
                    </body>
                    <body name="cart3/body" pos="-1.3 0 0">
                      <inertial pos="-1.2 0 0.4" mass="600" diaginertia="240.5 578 562.5"/>
                      <joint name="cart3/turntable" class="turntable"/>
                      <geom name="cart3/deck" class="deck" size="1.5 0.75 0.05" pos="-1.2 0 0.2"/>
                      <geom name="cart3/bed" class="bed" size="1.45 0.7 0.75" pos="-1.2 0 1"/>
                      <site name="axle9" class="axle" pos="-2.4 0 0"/>
                      <site name="cart3/rear_hitch" class="hitch_point" pos="-2.4 0 0"/>
                      <body name="cart3/wheel_left" pos="-2.4 0.6 0">
                        <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                        <joint name="cart3/wheel_left" class="wheel_spin"/>
                        <geom name="cart3/wheel_left/contact" class="wheel" size="0.2"/>
                        <geom name="cart3/wheel_left/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                        <geom name="cart3/wheel_left/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                        <geom name="cart3/wheel_left/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 0.09 0"/>
                      </body>
                      <body name="cart3/wheel_right" pos="-2.4 -0.6 0">
                        <inertial pos="0 0 0" mass="12" diaginertia="0.1425 0.24 0.1425"/>
                        <joint name="cart3/wheel_right" class="wheel_spin"/>
                        <geom name="cart3/wheel_right/contact" class="wheel" size="0.2"/>
                        <geom name="cart3/wheel_right/tyre" class="tyre" size="0.2 0.075" quat="0.707107 0.707107 0 0"/>
                        <geom name="cart3/wheel_right/hub" class="hub" size="0.11 0.08" quat="0.707107 0.707107 0 0"/>
                        <geom name="cart3/wheel_right/spoke" class="spoke" size="0.1 0.01 0.016" pos="0 -0.09 0"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="differential" springlength="0">
      <joint joint="tractor/wheel_rear_left" coef="0.5"/>
      <joint joint="tractor/wheel_rear_right" coef="0.5"/>
    </fixed>
  </tendon>

  <actuator>
    <general name="drive" tendon="differential" ctrlrange="-4 4" ctrllimited="true" forcelimited="true" forcerange="-8000 8000" gear="0.25" input="vel" biastype="affine" gainprm="27260" biasprm="0 0 -27260"/>
    <general name="steer_left" joint="tractor/knuckle_left" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="steer_right" joint="tractor/knuckle_right" ctrlrange="-1.09155 1.09155" ctrllimited="true" forcelimited="true" forcerange="-1000 1000" dyntype="pid" dynprm="0 0.923608" gaintype="pid" input="pos" biastype="affine" gainprm="0" biasprm="0 -303.25 -30.3222"/>
    <general name="brake_front_left" class="brake_front" joint="tractor/wheel_front_left"/>
    <general name="brake_front_right" class="brake_front" joint="tractor/wheel_front_right"/>
  </actuator>
</mujoco>
