"""The driver of the real arm: everything between ``RealArm`` and the bytes on the serial port.

``protocol`` (Dynamixel Protocol 1.0 packets), ``control_table`` (the AX-12A's registers as data),
``port`` and ``latency`` (the serial port and its reply timeouts), ``bus`` and ``bus_errors``
(``Bus`` on dynamixel-sdk), ``units`` and ``servo_map`` (ticks <-> radians through each joint's
reduction), ``servo_mounting`` (each servo's ID, zero offset and direction, in a TOML file),
``status``, ``motion`` (one move: its profile and waiting for arrival), ``real_arm``
(``RealArm``) and ``bringup`` (scan, set-id, calibrate). dynamixel-sdk is imported only when a
``Bus`` opens. The public names are re-exported by ``meiosis_lab.hardware``.
"""
