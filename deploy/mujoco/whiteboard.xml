<!-- The paper's push-and-slide whiteboard (Fig. 5, 6) as a structure for the `mujoco`
     platform backend: any geoms with their friction; the backend composes this file with the
     vehicle (omav.xml). Surface at x_W = 1.0 m facing -x_W, 0.4 m ahead of the tool tip at
     the start (vehicle at [0, 0, 1.5]). friction = Coulomb mu (felt tip on a whiteboard);
     the backend applies this friction[0] to the tip (its own contact is frictionless). The contact stiffness
     and damping are the tip's (omav.xml `tip_slide`, platform.mujoco.tip). -->
<mujoco model="whiteboard">
  <worldbody>
    <geom name="whiteboard" type="box" pos="1.01 0 1.5" size="0.01 1.0 0.8" friction="0.3 0 0"
          condim="3" rgba="0.95 0.95 0.95 1"/>
  </worldbody>
</mujoco>
