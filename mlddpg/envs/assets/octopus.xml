<!-- Octopus arm in a vertical plane (docs/plants.md#the-octopus-arm), the base of the generated model.
     mlddpg/envs/octopus.py adds, by name, the 24 free point-mass nodes (bodies upper_<i> and
     lower_<i>, i = 1..12, each with slide joints <node>_x and <node>_y), the 36 muscles as
     spatial tendons (dorsal_<i>, transversal_<i>, ventral_<i>) with one actuator each, and the
     food site. Pressure, drag and the surface-dependent gravity are passive forces added in a
     callback; MuJoCo's own gravity is off. The plane is MuJoCo's x-z plane, called (x, y). -->
<mujoco model="octopus">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.2" integrator="RK4" gravity="0 0 0"/>
  <default>
    <joint type="slide" limited="false" damping="0" armature="0"/>
    <site size="0.05"/>
    <tendon width="0.02"/>
    <general ctrllimited="true" ctrlrange="0 1" forcelimited="true" gaintype="affine" biastype="none"/>
  </default>
  <worldbody>
    <site name="upper_0" pos="0 0 1"/>
    <site name="lower_0" pos="0 0 0"/>
    <site name="food" pos="10 0 -1" size="0.15" rgba="1 0.5 0 1"/>
  </worldbody>
</mujoco>
