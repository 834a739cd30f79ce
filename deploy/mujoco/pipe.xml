<!-- A non-planar structure: a horizontal pipe (radius 0.1 m, axis along y_W) whose nearest
     line is 0.4 m ahead of the tool tip at the start (x_W = 1.0 m at z_W = 1.5 m). Pushing
     off the pipe's crest, the contact normal turns with the tip: the vehicle has to hold the
     tip on a curved surface. Painted steel: mu 0.3. -->
<mujoco model="pipe">
  <worldbody>
    <geom name="pipe" type="cylinder" pos="1.1 0 1.5" zaxis="0 1 0" size="0.1 1.0" friction="0.3 0 0"
          condim="3" rgba="0.7 0.7 0.75 1"/>
  </worldbody>
</mujoco>
