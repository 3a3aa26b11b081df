<!-- A uniform rod of mass 1 kg and length 1 m on a frictionless hinge at its upper end.

     Classic control's Pendulum-v1 as a MuJoCo model: theta = 0 is upright, gravity pulls the rod
     down, and theta'' = 3 g / (2 l) sin(theta) + 3 u / (m l^2). The rod's inertia is given
     explicitly (m l^2 / 12 about its centre, m l^2 / 3 about the hinge), and the semi-implicit
     Euler integrator with a 0.05 s step is the update classic Pendulum-v1 uses.
-->
<mujoco model="pendulum">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 0 -10" timestep="0.05" integrator="Euler"/>
  <worldbody>
    <light name="light" pos="0 -2 2" dir="0 1 -1"/>
    <camera name="side" pos="0 -3.5 0" xyaxes="1 0 0 0 0 1"/>
    <geom name="axle" type="cylinder" fromto="0 -0.06 0 0 0.06 0" size="0.05" rgba="0.2 0.2 0.2 1" contype="0" conaffinity="0"/>
    <body name="rod" pos="0 0 0">
      <joint name="hinge" type="hinge" axis="0 1 0" damping="0" armature="0"/>
      <inertial pos="0 0 0.5" mass="1" diaginertia="0.08333333333333333 0.08333333333333333 1e-6"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 1" size="0.04" rgba="0.8 0.3 0.3 1" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="torque" joint="hinge" gear="1" ctrllimited="true" ctrlrange="-2 2"/>
  </actuator>
</mujoco>
