<!-- The identification board (deploy/scenarios/identification.yaml) for the `mujoco`
     backend: a rough board 5 mm ahead of the tip (x_W = 0.605 m), mu 0.5. The shipped vehicle
     carries a straight rod, so the tip touches on the x_S axis (the analytic world's bent rod
     is not modelled here). -->
<mujoco model="identification_board">
  <worldbody>
    <geom name="board" type="box" pos="0.615 0 1.5" size="0.01 1.0 0.8" friction="0.5 0 0"
          condim="3" rgba="0.6 0.45 0.3 1"/>
  </worldbody>
</mujoco>
