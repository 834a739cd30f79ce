<!-- The tiltrotor OMAV with its contact rod, for the `mujoco` platform backend
     (common/devices/mujoco/, docs/mujoco.md). Included by the backend's generated top-level
     model together with a structure file; names the backend needs: joint `root` (free),
     joints `tilt0..5`, actuators `tilt0..5` (position servos), `thrust0u/0l .. 5u/5l`,
     sites `imu`, `ft`, `tip`, sensors `gyro`, `accel`, `ft_force`, `ft_torque`, geom `tip`.

     Frame S = the body `omav`: origin at the composite CoM, x_S along the rod. Geometry after
     ASL's RotorS omav.xacro: 6 arms at 30 + k 60 deg, 0.30 m, a coaxial rotor pair per arm at
     +-0.06 m on the tilt unit's z axis, tilt about the arm's radial axis.
     Masses: core 2.61 kg (2.30 kg published core, plus the rod mount and electronics, a
     stand-in), tilt units 6 x 0.290 kg (0.277 + 2 x 0.0065 published), rod 0.12 kg and tip
     0.03 kg (stand-ins): 4.50 kg in all, the project's vehicle.model.mass_kg.
     The core's CoM sits 0.023448 m behind the origin so the tool's 0.0612 kg m of moment is
     balanced and the composite CoM is the origin of S.

     Stand-ins for what is not published (every one a config value of platform.mujoco):
       thrust ceiling 20.8 N per rotor (RotorS c_f omega_max^2), motor time constant 0.0125 s
       (RotorS default, not identified on the OMAV), tilt servo 1.4 N m (XL430 class stall),
       slew 6 rad/s (applied by the backend on the reference), yaw drag 0.015 / 0.005 m.
     The tip's compliance is the slide joint `tip_slide` along the rod and `tip_slide_y`,
     `tip_slide_z` across it (stiffness in N/m, damping in N s/m, all three set from
     platform.mujoco.tip; armature 0.05 kg, so with the 0.03 kg ball omega dt <= 0.8 at 50 kN/m
     (explicit joint springs); 0.2 kg made the first touch a 45 N spike against the
     analytic wall's 17.8 N (mujoco_realism_walk, docs/mujoco.md); the lateral ones make
     the ball soft across the rod as well). Its contact is kept stiff
     (solref 2 ms, solimp 0.99-0.999, and solmix 1e6 so these, not the structure's, set the
     contact) and the joint sets the contact stiffness. The contact itself is frictionless
     (condim 1, priority 1 so the tip's condim wins over the structure's): the backend applies
     the structure geom's Coulomb friction (its friction[0]) to the ball itself, with true stick,
     because MuJoCo's friction rows, solved in one soft cone with this stiff normal, drop the
     sliding tip's normal force to zero one step in four (docs/mujoco.md). -->
<mujoco model="omav">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" gravity="0 0 -9.81"/>
  <default>
    <default class="rotor">
      <general dyntype="filter" dynprm="0.0125" gaintype="fixed" biastype="none"
               ctrllimited="true" ctrlrange="0 20.8"/>
    </default>
    <default class="servo">
      <position kp="20" ctrllimited="false" forcelimited="true" forcerange="-1.4 1.4"/>
    </default>
    <default class="tilt_unit">
      <joint type="hinge" axis="1 0 0" damping="0.25" armature="0.001"/>
      <geom type="cylinder" size="0.1143 0.004" contype="0" conaffinity="0" rgba="0.2 0.2 0.2 0.4"/>
    </default>
  </default>
  <worldbody>
    <body name="omav" pos="0 0 1.5">
      <freejoint name="root"/>
      <inertial pos="-0.023448 0 0" mass="2.61" diaginertia="0.0075 0.010939 0.01369"/>
      <geom name="core" type="box" size="0.12 0.12 0.04" contype="0" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
      <site name="imu" pos="0 0 0"/>
      <!-- Arms k = 0..5 at 30 + k 60 deg: body x = radial (the tilt axis), y = tangential. -->
      <body name="arm0" pos="0.259808 0.15 0" euler="0 0 0.523599">
        <joint name="tilt0" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor0u" pos="0 0 0.06"/><site name="rotor0l" pos="0 0 -0.06"/>
      </body>
      <body name="arm1" pos="0 0.3 0" euler="0 0 1.570796">
        <joint name="tilt1" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor1u" pos="0 0 0.06"/><site name="rotor1l" pos="0 0 -0.06"/>
      </body>
      <body name="arm2" pos="-0.259808 0.15 0" euler="0 0 2.617994">
        <joint name="tilt2" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor2u" pos="0 0 0.06"/><site name="rotor2l" pos="0 0 -0.06"/>
      </body>
      <body name="arm3" pos="-0.259808 -0.15 0" euler="0 0 3.665191">
        <joint name="tilt3" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor3u" pos="0 0 0.06"/><site name="rotor3l" pos="0 0 -0.06"/>
      </body>
      <body name="arm4" pos="0 -0.3 0" euler="0 0 4.712389">
        <joint name="tilt4" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor4u" pos="0 0 0.06"/><site name="rotor4l" pos="0 0 -0.06"/>
      </body>
      <body name="arm5" pos="0.259808 -0.15 0" euler="0 0 5.759587">
        <joint name="tilt5" class="tilt_unit"/>
        <inertial pos="0 0 0" mass="0.29" diaginertia="3.43e-4 1.32e-3 1.0e-3"/>
        <geom class="tilt_unit" pos="0 0 0.06"/><geom class="tilt_unit" pos="0 0 -0.06"/>
        <site name="rotor5u" pos="0 0 0.06"/><site name="rotor5l" pos="0 0 -0.06"/>
      </body>
      <!-- The rod on its F/T sensor at the mount, 0.15 m ahead of the CoM along x_S. -->
      <body name="rod" pos="0.15 0 0">
        <site name="ft" pos="0 0 0"/>
        <inertial pos="0.215 0 0" mass="0.12" diaginertia="1e-5 1.85e-3 1.85e-3"/>
        <geom name="rod" type="capsule" fromto="0 0 0 0.43 0 0" size="0.008" contype="0" conaffinity="0" rgba="0.8 0.8 0.8 1"/>
        <body name="tip" pos="0.43 0 0">
          <joint name="tip_slide" type="slide" axis="1 0 0" stiffness="2000" damping="30" armature="0.05"/>
          <joint name="tip_slide_y" type="slide" axis="0 1 0" stiffness="2000" damping="30" armature="0.05"/>
          <joint name="tip_slide_z" type="slide" axis="0 0 1" stiffness="2000" damping="30" armature="0.05"/>
          <inertial pos="0 0 0" mass="0.03" diaginertia="5e-6 5e-6 5e-6"/>
          <geom name="tip" type="sphere" size="0.02" friction="0 0 0" condim="1" priority="1" solref="0.002 1"
                solimp="0.99 0.999 0.001" solmix="1000000" rgba="0.9 0.3 0.2 1"/>
          <site name="tip" pos="0.02 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="tilt0" joint="tilt0" class="servo"/><position name="tilt1" joint="tilt1" class="servo"/>
    <position name="tilt2" joint="tilt2" class="servo"/><position name="tilt3" joint="tilt3" class="servo"/>
    <position name="tilt4" joint="tilt4" class="servo"/><position name="tilt5" joint="tilt5" class="servo"/>
    <!-- Thrust along each rotor site's z, yaw drag about it: arms spin alternately, the pair
         of an arm counter-rotates; lower rotors have the smaller published moment constant. -->
    <general name="thrust0u" site="rotor0u" class="rotor" gear="0 0 1 0 0 0.015"/>
    <general name="thrust0l" site="rotor0l" class="rotor" gear="0 0 1 0 0 -0.005"/>
    <general name="thrust1u" site="rotor1u" class="rotor" gear="0 0 1 0 0 -0.015"/>
    <general name="thrust1l" site="rotor1l" class="rotor" gear="0 0 1 0 0 0.005"/>
    <general name="thrust2u" site="rotor2u" class="rotor" gear="0 0 1 0 0 0.015"/>
    <general name="thrust2l" site="rotor2l" class="rotor" gear="0 0 1 0 0 -0.005"/>
    <general name="thrust3u" site="rotor3u" class="rotor" gear="0 0 1 0 0 -0.015"/>
    <general name="thrust3l" site="rotor3l" class="rotor" gear="0 0 1 0 0 0.005"/>
    <general name="thrust4u" site="rotor4u" class="rotor" gear="0 0 1 0 0 0.015"/>
    <general name="thrust4l" site="rotor4l" class="rotor" gear="0 0 1 0 0 -0.005"/>
    <general name="thrust5u" site="rotor5u" class="rotor" gear="0 0 1 0 0 -0.015"/>
    <general name="thrust5l" site="rotor5l" class="rotor" gear="0 0 1 0 0 0.005"/>
  </actuator>
  <sensor>
    <gyro name="gyro" site="imu"/>
    <accelerometer name="accel" site="imu"/>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
  </sensor>
</mujoco>
