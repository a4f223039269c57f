# Rig configuration (format qcar-rig/1) for `python -m qcar run ... --backend hardware --rig-config <this file>`
# and `python -m qcar emulate --rig-config <this file>`.  This example drives the loopback emulator;
# a lab copies it and changes the addresses and, above all, the limits and their sources.
format: qcar-rig/1

rig:                         # the real-time target (measurements are accepted from this address only)
  name: qcar-emulator
  address: 127.0.0.1
  port: 47601

host:                        # this computer
  bind_address: 127.0.0.1    # loopback; a lab network interface needs allow_remote: true
  port: 0                    # 0: any free port (the target answers to the sender of HELLO)
  allow_remote: false

sample_rate_Hz: 1000.0       # the target's tick rate; every experiment must use it (params.yaml: 1000 Hz)
handshake_timeout_s: 1.0

safety:                      # no defaults: a missing field is an error and nothing is sent to the rig
  margin: 0.2                # every limit below is used as value × (1 - margin)
  limits:
    upper_force_N:
      value: 137.0
      source: "XTB38 continuous force, lower end of the range (thesis §4.1.1; qcar.sim.rig.force_limit)"
    upper_stroke_m:
      value: 0.05
      source: "params.yaml rig.stroke_m (the thesis does not state the travel; measure your rig's end stops)"
    upper_velocity_m_s:
      value: 1.0
      source: "assumed for the emulator; use the drive's rated speed"
    road_stroke_m:
      value: 0.06
      source: "assumed for the emulator (road profiles peak at 4.5 cm, §5.2, within 0.06 × 0.8); use the lower motor's travel"
    road_velocity_m_s:
      value: 6.2
      source: "XTB38 maximum velocity without payload (thesis §4.1.1), if the lower motor is an XTB38 like the upper one; the ideal §4.3.1 step asks 10 m/s for one sample and is refused: run the step with rise_s (e.g. 0.01 s) in --config"
  ramp_in_s: 0.2             # raised-cosine ramp-in of every command (road profiles start off zero); 0 keeps the inputs unchanged
  ramp_out_s: 0.5            # after the run, the last command is ramped to zero over this time
  estop_ramp_s: 0.05         # ramp to zero after Ctrl-C or a stop key (q, space, Esc)
  watchdog_s: 0.05           # no valid measurement for this long: zero force, STOP, recording aborted (<= 0.5 s)
  max_missed_commands: 10    # this many ticks in a row without a host command (a stalled host) stop the run

dry_run:
  parameters: tuned          # nominal model of the dry run and the controller check: tuned (§4.3.2) or fitted

emulator:                    # used by `python -m qcar emulate` only
  bind_address: 127.0.0.1
  port: 47601
  speed: 1.0                 # 1: real time; 2: twice as fast; 0: lockstep (waits for every command)
  parameters: tuned
  sensors: standin           # params.yaml sensor noise, seeded by the experiment's seed; or none
  post_command_sample: true  # sample groups taken right after each command (see PROTOCOL.md, Timing)
  target_watchdog_s: 0.05    # two sample periods .. twice safety.watchdog_s (the host refuses others)
  lockstep_timeout_s: 0.05
