<!-- biteband-sim: the instrumented fork ("forque"): 3D-printed holder, ATI Nano25 6-axis force/torque
     sensor, a stainless dinner fork with four tines, and the wrist RGB-D camera (a RealSense D415
     stand-in) beside the fork.

     Frames: the body "fork" has the sensor's measurement frame (the Nano25's tool side, site "ft");
     its z axis points along the tines from handle to tips, x along the row of tines. The site "tool"
     sits at the centre of the four tine tips with the same orientation. Lengths in metres, masses in
     kilograms. Sources of every dimension: README.md here. The forque is attached at the JACO's
     "wristsite" in code (biteband_sim/scene/compose.py); opened alone it stands in an empty world, tines up.
     Licence: BSD-3-Clause (LICENSE at the repository root). -->
<mujoco model="forque">
  <compiler angle="radian"/>

  <default>
    <!-- Every geom here both collides and is drawn (group 0): the "collision" classes carry the
         fork's collision masks (biteband_sim/scene/collision.py). -->
    <default class="collision">
      <!-- holder, sensor, handle, head: contype ARM_BIT = 2, conaffinity 0 (they collide with the
           environment and the food, whose conaffinity carries ARM_BIT) -->
      <geom contype="2" conaffinity="0"/>
      <!-- Stainless steel: density that gives the handle, head and tines the fork's 40 g
           (FORK_MASS_KG / their volume, 9469.69696969697 kg/m^3); dry steel friction 0.3. -->
      <default class="steel">
        <geom material="steel" density="9469.69696969697"/>
      </default>
      <!-- Tines: each has a contype bit of its own (TINE_BITS: 8, 16, 32, 64) that the food's
           conaffinity carries while the tine is outside the item (physics/skewer.py clears it when
           the tine pierces); condim 3 and priority 1, so a tine's friction is the pair's. -->
      <default class="tine">
        <geom material="steel" density="9469.69696969697" friction="0.3 0.005 0.0001" condim="3" priority="1"/>
        <default class="tine0">
          <geom contype="8"/>
        </default>
        <default class="tine1">
          <geom contype="16"/>
        </default>
        <default class="tine2">
          <geom contype="32"/>
        </default>
        <default class="tine3">
          <geom contype="64"/>
        </default>
      </default>
    </default>
    <!-- Frames and markers, hidden (group 4). -->
    <default class="marker">
      <site group="4"/>
    </default>
  </default>

  <asset>
    <material name="steel" rgba="0.78 0.79 0.82 1" specular="0.8" shininess="0.8"/>
    <!-- A tapered tine tip (a frustum, 5 mm long) from the shank's 2 x 1.5 mm
         cross-section to a 0.4 x 0.4 mm square tip. -->
    <mesh name="tine_tip" vertex="-0.001 -0.00075 0 0.001 -0.00075 0 0.001 0.00075 0 -0.001 0.00075 0 -0.0002 -0.0002 0.005 0.0002 -0.0002 0.005 0.0002 0.0002 0.005 -0.0002 0.0002 0.005" face="0 2 1 0 3 2 4 5 6 4 6 7 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 3 0 4 3 4 7"/>
  </asset>

  <worldbody>
    <!-- Attachment frame: the JACO's wrist site puts this body's origin at the wrist flange. -->
    <body name="forque">
      <!-- the Nano25's mounting half (on the wrist) -->
      <body name="ft_mount">
        <!-- ATI Nano25: 25 mm diameter, 21.6 mm tall, 63.4 g, its tool face at z = 0 -->
        <geom name="nano25" class="collision" type="cylinder" size="0.0125 0.0108" pos="0 0 -0.0108" mass="0.0634" rgba="0.55 0.55 0.58 1"/>
        <!-- Everything the sensor measures: welded to the sensor (no joint), so the force and torque
             sensors at "ft" report what the fork transmits to the mount. -->
        <body name="fork">
          <site name="ft" class="marker" size="0.004" rgba="1 0 0 0.3"/>
          <!-- holder clamping the handle: 16 x 12 x 30 mm, 18 g (PLA) -->
          <geom name="holder" class="collision" type="box" size="0.008 0.006 0.015" pos="0 0 0.015" mass="0.018" rgba="0.15 0.35 0.75 1"/>
          <!-- handle 100 x 10 x 3 mm from z = 0.01 (inside the holder); head 12 mm long, 24 mm wide -->
          <geom name="handle" class="steel" type="box" size="0.005 0.0015 0.05" pos="0 0 0.060000000000000005"/>
          <geom name="head" class="steel" type="box" size="0.012 0.0015 0.006" pos="0 0 0.116"/>
          <!-- four tines from z = 0.122, centres 6.5 mm apart along x: a 25 mm shank
               (2 x 1.5 mm) and a 5 mm tapered tip -->
          <geom name="tine0_shank" class="tine0" type="box" size="0.001 0.00075 0.0125" pos="-0.00975 0 0.1345"/>
          <geom name="tine0_tip" class="tine0" type="mesh" mesh="tine_tip" pos="-0.00975 0 0.147"/>
          <geom name="tine1_shank" class="tine1" type="box" size="0.001 0.00075 0.0125" pos="-0.00325 0 0.1345"/>
          <geom name="tine1_tip" class="tine1" type="mesh" mesh="tine_tip" pos="-0.00325 0 0.147"/>
          <geom name="tine2_shank" class="tine2" type="box" size="0.001 0.00075 0.0125" pos="0.00325 0 0.1345"/>
          <geom name="tine2_tip" class="tine2" type="mesh" mesh="tine_tip" pos="0.00325 0 0.147"/>
          <geom name="tine3_shank" class="tine3" type="box" size="0.001 0.00075 0.0125" pos="0.00975 0 0.1345"/>
          <geom name="tine3_tip" class="tine3" type="mesh" mesh="tine_tip" pos="0.00975 0 0.147"/>
          <!-- the tool point: the centre of the four tine tips, z = TOOL_Z_M -->
          <site name="tool" class="marker" pos="0 0 0.152" size="0.002" rgba="0 1 0 0.5"/>
        </body>
        <!-- Wrist RGB-D camera (RealSense D415 colour imager's 42.5 deg vertical field of view),
             6 cm off the handle on the fork's back side and 2 cm behind the sensor face, aimed at the
             fork axis 25 cm ahead (near the tips and the food); x along the tine row. -->
        <camera name="wrist_rgbd" pos="0 -0.06 0.02" xyaxes="1 0 0 0 -0.9676172723968439 0.25242189714700275" fovy="42.5"/>
      </body>
    </body>
  </worldbody>

  <sensor>
    <force name="ft_force" site="ft"/>
    <torque name="ft_torque" site="ft"/>
  </sensor>
</mujoco>
