<!-- Two-link arm in a vertical plane (docs/plants.md#the-2-link-arm).
     The arm moves in the x-z plane; theta_1 is measured from hanging straight down, theta_2
     relative to link 1; a positive angle swings the tip towards +x. Numbers here are the
     defaults of params.yaml (arm2); TwoLinkArmPlant overrides them through MjSpec. -->
<mujoco model="arm2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <joint type="hinge" axis="0 -1 0" limited="true" range="-1.5707963267948966 1.5707963267948966"/>
    <geom type="capsule" size="0.05" contype="0" conaffinity="0"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <site name="base" pos="0 0 0" size="0.03"/>
    <body name="upper_arm" pos="0 0 0">
      <joint name="shoulder" damping="1.0"/>
      <geom name="upper_arm_geom" fromto="0 0 0 0 0 -1" mass="0.5"/>
      <site name="shoulder_site" pos="0 0 0" size="0.02"/>
      <body name="forearm" pos="0 0 -1">
        <joint name="elbow" damping="0.5"/>
        <geom name="forearm_geom" fromto="0 0 0 0 0 -1" mass="0.5"/>
        <site name="elbow_site" pos="0 0 0" size="0.02"/>
        <site name="tip" pos="0 0 -1" size="0.02"/>
      </body>
    </body>
    <body name="reference" mocap="true" pos="0 0 -2">
      <site name="reference_site" size="0.04" rgba="1 0 0 1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_motor" joint="shoulder" gear="15"/>
    <motor name="elbow_motor" joint="elbow" gear="7.5"/>
  </actuator>
</mujoco>
