# mqa-ur-driver-node configuration (validated at load).
dds:
  health_period_s: 1.0
driver:
  backend: sim              # sim: JointTrajectory to the sim node | urscript: a real UR
  robot_host: 127.0.0.1     # urscript: the controller (secondary interface)
  robot_port: 30002
  connect_timeout_ms: 2000
  send_timeout_ms: 2000
  sim_timeout_s: 60
  sim_health_timeout_s: 3   # a push in flight fails when the sim's heartbeat is silent this long
  frame_timeout_s: 5        # a push waits this long for the frame after the last push
  joint_speed_rad_s: 1.05
  joint_accel_rad_s2: 1.4
  tool_speed_m_s: 0.25
  tool_accel_m_s2: 1.2
  push_speed_m_s: 0.1
