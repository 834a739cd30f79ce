<!-- No structure: the vehicle flies free (the omnidirectional test of the paper, Fig. 4). -->
<mujoco model="free_flight">
  <worldbody/>
</mujoco>
