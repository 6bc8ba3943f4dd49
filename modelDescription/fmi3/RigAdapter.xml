<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="RigAdapter" instantiationToken="{585bbcc2-3c63-5e52-8115-85644caaef4e}" description="The aero-pendulum rig over a serial link (protocol v1): the AeroPendulum FMU&apos;s interface backed by hardware, with wall-clock pacing, interlocks and the fault handling of RIG.md." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="RigAdapter" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="false" canSerializeFMUState="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="V" unit="V"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2 in deg/s2" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64Type name="s" unit="s"/>
    <EnumerationType name="EscMode">
      <Item name="split" value="1" description="two unidirectional ESCs: u &gt; 0 drives A, u &lt; 0 drives B"/>
      <Item name="bidirectional" value="2" description="two 3D ESCs mirrored: A = N + k u, B = N - k u"/>
      <Item name="differential" value="3" description="split with an idle bias on both motors"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: parameter checks, mode changes, faults"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.002"/>
  <ModelVariables>
    <Float64 name="time" valueReference="44" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="0" description="Motor voltage command from the controller" causality="input" variability="continuous" declaredType="V" start="0"/>
    <Float64 name="u_dist" valueReference="1" description="Actuator disturbance added to u before the clamp" causality="input" variability="continuous" declaredType="V" start="0"/>
    <Float64 name="tau_d" valueReference="2" description="Disturbance torque: the rig cannot apply one (a non-zero value is warned about)" causality="input" variability="continuous" declaredType="N.m" start="0"/>
    <Float64 name="theta" valueReference="3" description="Arm pitch angle from the encoder" causality="output" variability="continuous" declaredType="rad in deg"/>
    <Float64 name="thetadot" valueReference="4" description="Arm pitch rate (filtered count differences)" causality="output" variability="continuous" declaredType="rad/s in deg/s"/>
    <Float64 name="thetaddot" valueReference="5" description="Arm pitch acceleration (filtered)" causality="output" variability="continuous" declaredType="rad/s2 in deg/s2"/>
    <Float64 name="sample_age" valueReference="6" description="Age of the telemetry sample behind the outputs" causality="output" variability="continuous" declaredType="s"/>
    <Float64 name="rtt" valueReference="7" description="Last command round trip" causality="output" variability="continuous" declaredType="s"/>
    <Int32 name="rig_status" valueReference="8" description="The rig&apos;s status bits" causality="output" variability="discrete"/>
    <Int32 name="crc_errors" valueReference="9" description="Bad frames received" causality="output" variability="discrete"/>
    <Int32 name="late_steps" valueReference="10" description="Steps that ended late" causality="output" variability="discrete"/>
    <Int32 name="lost_telemetry" valueReference="11" description="Telemetry frames missing from the sequence (lost on the line, or dropped by a full rig buffer)" causality="output" variability="discrete"/>
    <Int32 name="rig_rx_errors" valueReference="12" description="The rig&apos;s count of bad frames and lost bytes it received (wraps at 256)" causality="output" variability="discrete"/>
    <Float64 name="u_applied" valueReference="13" description="Voltage commanded in the last step (after the clamp)" causality="output" variability="continuous" declaredType="V"/>
    <String name="port" valueReference="14" description="Serial device (a udev symlink keyed on the serial number is safest)" causality="parameter" variability="fixed" initial="exact">
      <Start value="/dev/ttyACM0"/>
    </String>
    <Int32 name="baud" valueReference="15" description="Baud rate" causality="parameter" variability="fixed" initial="exact" min="1" start="250000"/>
    <Float64 name="hello_timeout" valueReference="16" description="Handshake timeout (covers the DTR reset)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="3"/>
    <Float64 name="comm_timeout" valueReference="17" description="No valid telemetry for this long is a fault" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.1"/>
    <Int32 name="rig_watchdog_ms" valueReference="18" description="Requested rig watchdog, ms (the rig clamps to 20-500)" causality="parameter" variability="fixed" initial="exact" min="0" start="100"/>
    <Int32 name="telemetry_period_us" valueReference="19" description="Requested telemetry period, us (the rig rounds to its 2 ms tick, 1-32 ticks)" causality="parameter" variability="fixed" initial="exact" min="0" max="64000" start="2000"/>
    <Int32 name="encoder_cpr" valueReference="20" description="Expected counts per revolution (0 = the rig&apos;s)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Boolean name="zero_capture" valueReference="21" description="Capture the zero at initialisation (pendulum at rest)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="theta_offset" valueReference="22" description="Offset subtracted from the angle" causality="parameter" variability="fixed" initial="exact" declaredType="rad in deg" start="0"/>
    <Float64 name="theta_sign" valueReference="23" description="+1 or -1: sign convention of the plant model" causality="parameter" variability="fixed" initial="exact" min="-1" max="1" start="1"/>
    <Float64 name="V_max" valueReference="24" description="Input clamp" causality="parameter" variability="fixed" initial="exact" declaredType="V" min="0" start="12"/>
    <Enumeration name="esc_mode" valueReference="25" description="Voltage-to-pulse mapping" causality="parameter" variability="fixed" initial="exact" declaredType="EscMode" start="1"/>
    <Float64 name="pulse_min_us" valueReference="26" description="Lowest pulse, us" causality="parameter" variability="fixed" initial="exact" min="0" start="1000"/>
    <Float64 name="pulse_max_us" valueReference="27" description="Highest pulse, us" causality="parameter" variability="fixed" initial="exact" min="0" start="2000"/>
    <Float64 name="pulse_neutral_us" valueReference="28" description="Neutral pulse of 3D ESCs, us" causality="parameter" variability="fixed" initial="exact" min="0" start="1500"/>
    <Float64 name="pulse_idle_us" valueReference="29" description="Idle (off) pulse of unidirectional ESCs, us" causality="parameter" variability="fixed" initial="exact" min="0" start="1000"/>
    <Float64 name="deadband_V" valueReference="30" description="|u| below this gives the off pulse" causality="parameter" variability="fixed" initial="exact" declaredType="V" min="0" start="0.05"/>
    <Float64 name="theta_limit" valueReference="31" description="Host-side angle trip" causality="parameter" variability="fixed" initial="exact" declaredType="rad in deg" min="0" start="1.4"/>
    <Boolean name="realtime" valueReference="32" description="Pace each step to the wall clock (absolute deadlines)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="realtime_factor" valueReference="33" description="Simulated seconds per wall second" causality="parameter" variability="fixed" initial="exact" min="0" start="1"/>
    <Float64 name="max_lateness" valueReference="34" description="Lateness beyond which the motors stop" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.02"/>
    <Float64 name="velocity_filter_tau" valueReference="35" description="Low-pass of the rate estimates" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.005"/>
    <Boolean name="auto_arm" valueReference="36" description="Arm the motors in the first step, once its size is one the rig keeps" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="arm_delay" valueReference="37" description="ESC arming time after ARMED" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="3"/>
    <Int32 name="max_consecutive_bad" valueReference="38" description="Consecutive bad frames before a fault" causality="parameter" variability="fixed" initial="exact" min="1" start="10"/>
    <Int32 name="stale_steps" valueReference="39" description="Steps whose telemetry sample was older than three periods (within comm_timeout: outputs hold, the step succeeds)" causality="output" variability="discrete"/>
    <Float64 name="lateness" valueReference="40" description="How late the last step&apos;s wall-clock deadline was when its command had gone out" causality="output" variability="continuous" declaredType="s"/>
    <Int32 name="stop_frames" valueReference="41" description="STOP frames written to the rig (3 per stop; readable after fmi2Terminate or an error)" causality="output" variability="discrete"/>
    <Int32 name="estop_frames" valueReference="42" description="ESTOP frames written to the rig" causality="output" variability="discrete"/>
    <Int32 name="stop_verified" valueReference="43" description="1: telemetry showed the motors disarmed after the last stop; 0: none did within 100 ms; -1: no stop yet" causality="output" variability="discrete"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="4" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="5" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="6" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="7" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="8" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="9" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="10" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="11" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="12" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="13" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="39" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="40" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="41" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="42" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="43" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
  </ModelStructure>
</fmiModelDescription>
