<!--
  quadsim quadrotor: a 250 mm-class X-configuration airframe of 1.30 kg carrying a Jetson-class
  computer and a RealSense D435i-like depth camera (the vehicle of the paper's Sec. IV-A).

  Frames: world z-up (ENU); body x forward, y left, z up. Rotor numbering (top view):
      rotor_fl (+x,+y)  rotor_fr (+x,-y)  rotor_br (-x,-y)  rotor_bl (-x,+y)
  Diagonal rotors spin the same way: fl and br counter-clockwise seen from above (reaction
  torque on the body along -z), fr and bl clockwise (reaction torque along +z).

  Mass budget (kg): core 0.930 (computer, battery, flight controller), arms 4 x 0.020,
  motors 4 x 0.045, propellers 4 x 0.005, camera 0.072, landing legs 4 x 0.005 = 1.302.
  Inertia is computed by MuJoCo from these geoms (inertiafromgeom), so it matches the geometry.
  Collision geoms: the core box, the four propeller discs and the four legs;
  arms, motors and camera housing are visual (they lie within the core and propeller envelopes,
  up to the camera's 1.5 cm nose).

  Actuators: thrust along the rotor site's z axis, 0 to 9.6 N each (total 38.4 N, thrust-to-weight
  3.0), with a reaction yaw torque of 0.016 m x thrust, and a first-order motor lag
  (dyntype filter, time constant 0.02 s).

  znear/zfar are fractions of the model extent, which is fixed to 10 m by <statistic>, so the
  near plane is 0.05 m and the far plane 100 m for every composed world.
-->
<mujoco model="quadsim_quadrotor">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" density="0" viscosity="0"/>
  <statistic extent="10" center="0 0 1"/>

  <visual>
    <global offwidth="1280" offheight="720" fovy="50"/>
    <map znear="0.005" zfar="10"/>
    <quality shadowsize="0" offsamples="0" numslices="16" numstacks="2" numquads="1"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <material name="frame" rgba="0.15 0.15 0.17 1"/>
    <material name="arm" rgba="0.25 0.25 0.28 1"/>
    <material name="motor" rgba="0.7 0.7 0.72 1"/>
    <material name="prop_ccw" rgba="0.2 0.5 0.9 0.6"/>
    <material name="prop_cw" rgba="0.9 0.4 0.2 0.6"/>
    <material name="camera" rgba="0.6 0.6 0.65 1"/>
  </asset>

  <default>
    <default class="vehicle">
      <geom contype="1" conaffinity="1" condim="3" friction="0.8 0.02 0.001"/>
    </default>
    <!-- parts inside the collision envelope of the core and the propeller discs: they carry mass
         and are drawn, but take no part in collision detection (fewer geom pairs per step) -->
    <default class="visual">
      <geom contype="0" conaffinity="0"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="0 0 30" dir="-0.3 -0.2 -1" diffuse="0.6 0.6 0.6"
           castshadow="true"/>
    <body name="quadrotor" pos="0 0 0.08">
      <freejoint name="root"/>
      <!-- airframe core: computer, battery, flight controller -->
      <geom name="core" class="vehicle" type="box" size="0.06 0.035 0.025" mass="0.930"
            material="frame"/>
      <!-- arms, centre to motor, 0.125 m each (250 mm motor-to-motor diagonal) -->
      <geom name="arm_fl" class="visual" type="capsule" fromto="0 0 0  0.0884  0.0884 0"
            size="0.006" mass="0.02" material="arm"/>
      <geom name="arm_fr" class="visual" type="capsule" fromto="0 0 0  0.0884 -0.0884 0"
            size="0.006" mass="0.02" material="arm"/>
      <geom name="arm_br" class="visual" type="capsule" fromto="0 0 0 -0.0884 -0.0884 0"
            size="0.006" mass="0.02" material="arm"/>
      <geom name="arm_bl" class="visual" type="capsule" fromto="0 0 0 -0.0884  0.0884 0"
            size="0.006" mass="0.02" material="arm"/>
      <!-- motors -->
      <geom name="motor_fl" class="visual" type="cylinder" pos=" 0.0884  0.0884 0.008"
            size="0.014 0.01" mass="0.045" material="motor"/>
      <geom name="motor_fr" class="visual" type="cylinder" pos=" 0.0884 -0.0884 0.008"
            size="0.014 0.01" mass="0.045" material="motor"/>
      <geom name="motor_br" class="visual" type="cylinder" pos="-0.0884 -0.0884 0.008"
            size="0.014 0.01" mass="0.045" material="motor"/>
      <geom name="motor_bl" class="visual" type="cylinder" pos="-0.0884  0.0884 0.008"
            size="0.014 0.01" mass="0.045" material="motor"/>
      <!-- 5-inch propeller discs, also the rotor collision geoms -->
      <geom name="prop_fl" class="vehicle" type="cylinder" pos=" 0.0884  0.0884 0.022"
            size="0.0635 0.004" mass="0.005" material="prop_ccw"/>
      <geom name="prop_fr" class="vehicle" type="cylinder" pos=" 0.0884 -0.0884 0.022"
            size="0.0635 0.004" mass="0.005" material="prop_cw"/>
      <geom name="prop_br" class="vehicle" type="cylinder" pos="-0.0884 -0.0884 0.022"
            size="0.0635 0.004" mass="0.005" material="prop_ccw"/>
      <geom name="prop_bl" class="vehicle" type="cylinder" pos="-0.0884  0.0884 0.022"
            size="0.0635 0.004" mass="0.005" material="prop_cw"/>
      <!-- D435i-like depth camera housing on the nose -->
      <geom name="camera_housing" class="visual" type="box" pos="0.075 0 0"
            size="0.0125 0.045 0.0125" mass="0.072" material="camera"/>
      <!-- landing legs: the only geoms allowed to touch the ground -->
      <geom name="leg_fl" class="vehicle" type="capsule" fromto=" 0.05  0.05 -0.025  0.05  0.05 -0.07"
            size="0.005" mass="0.005" material="arm"/>
      <geom name="leg_fr" class="vehicle" type="capsule" fromto=" 0.05 -0.05 -0.025  0.05 -0.05 -0.07"
            size="0.005" mass="0.005" material="arm"/>
      <geom name="leg_br" class="vehicle" type="capsule" fromto="-0.05 -0.05 -0.025 -0.05 -0.05 -0.07"
            size="0.005" mass="0.005" material="arm"/>
      <geom name="leg_bl" class="vehicle" type="capsule" fromto="-0.05  0.05 -0.025 -0.05  0.05 -0.07"
            size="0.005" mass="0.005" material="arm"/>

      <!-- rotor sites: thrust along +z of each site -->
      <site name="rotor_fl" pos=" 0.0884  0.0884 0.022" size="0.005"/>
      <site name="rotor_fr" pos=" 0.0884 -0.0884 0.022" size="0.005"/>
      <site name="rotor_br" pos="-0.0884 -0.0884 0.022" size="0.005"/>
      <site name="rotor_bl" pos="-0.0884  0.0884 0.022" size="0.005"/>
      <site name="imu" pos="0 0 0" size="0.005"/>

      <!-- forward depth camera, D435i-like (58 deg vertical field of view; 87 deg horizontal at
           the D435's 16:9 aspect). MuJoCo cameras look along their -z axis with +y up. -->
      <camera name="depth" pos="0.09 0 0" xyaxes="0 -1 0 0 0 1" fovy="58"/>
      <!-- chase camera: follows the centre of mass without turning with it -->
      <camera name="chase" mode="trackcom" pos="-1.8 0 0.9" xyaxes="0 -1 0 0.423 0 0.906"
              fovy="60"/>
    </body>
  </worldbody>

  <actuator>
    <general name="thrust_fl" site="rotor_fl" gear="0 0 1 0 0 -0.016" dyntype="filter"
             dynprm="0.02" ctrllimited="true" ctrlrange="0 9.6"/>
    <general name="thrust_fr" site="rotor_fr" gear="0 0 1 0 0 0.016" dyntype="filter"
             dynprm="0.02" ctrllimited="true" ctrlrange="0 9.6"/>
    <general name="thrust_br" site="rotor_br" gear="0 0 1 0 0 -0.016" dyntype="filter"
             dynprm="0.02" ctrllimited="true" ctrlrange="0 9.6"/>
    <general name="thrust_bl" site="rotor_bl" gear="0 0 1 0 0 0.016" dyntype="filter"
             dynprm="0.02" ctrllimited="true" ctrlrange="0 9.6"/>
  </actuator>

  <sensor>
    <accelerometer name="imu_acc" site="imu"/>
    <gyro name="imu_gyro" site="imu"/>
  </sensor>
</mujoco>
