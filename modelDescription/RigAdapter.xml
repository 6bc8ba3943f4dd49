<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RigAdapter" guid="{f7b0b2d9-3a2b-5c29-8e51-6a3b77274ebf}" description="The aero-pendulum rig over a serial link (protocol v1): the AeroPendulum FMU&apos;s interface backed by hardware, with wall-clock pacing, interlocks and the fault handling of RIG.md." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RigAdapter" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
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
    <SimpleType name="EscMode">
      <Enumeration>
        <Item name="split" value="1" description="two unidirectional ESCs: u &gt; 0 drives A, u &lt; 0 drives B"/>
        <Item name="bidirectional" value="2" description="two 3D ESCs mirrored: A = N + k u, B = N - k u"/>
        <Item name="differential" value="3" description="split with an idle bias on both motors"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: parameter checks, mode changes, faults"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.002"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" description="Motor voltage command from the controller" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_dist" valueReference="1" description="Actuator disturbance added to u before the clamp" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_d" valueReference="2" description="Disturbance torque: the rig cannot apply one (a non-zero value is warned about)" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="3" description="Arm pitch angle from the encoder" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="thetadot" valueReference="4" description="Arm pitch rate (filtered count differences)" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="thetaddot" valueReference="5" description="Arm pitch acceleration (filtered)" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="sample_age" valueReference="6" description="Age of the telemetry sample behind the outputs" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rtt" valueReference="7" description="Last command round trip" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rig_status" valueReference="8" description="The rig&apos;s status bits" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="crc_errors" valueReference="9" description="Bad frames received" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="late_steps" valueReference="10" description="Steps that ended late" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="lost_telemetry" valueReference="11" description="Telemetry frames missing from the sequence (lost on the line, or dropped by a full rig buffer)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="rig_rx_errors" valueReference="12" description="The rig&apos;s count of bad frames and lost bytes it received (wraps at 256)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="u_applied" valueReference="13" description="Voltage commanded in the last step (after the clamp)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="port" valueReference="14" description="Serial device (a udev symlink keyed on the serial number is safest)" causality="parameter" variability="fixed" initial="exact">
      <String start="/dev/ttyACM0"/>
    </ScalarVariable>
    <ScalarVariable name="baud" valueReference="15" description="Baud rate" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="250000"/>
    </ScalarVariable>
    <ScalarVariable name="hello_timeout" valueReference="16" description="Handshake timeout (covers the DTR reset)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="comm_timeout" valueReference="17" description="No valid telemetry for this long is a fault" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="rig_watchdog_ms" valueReference="18" description="Requested rig watchdog, ms (the rig clamps to 20-500)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="telemetry_period_us" valueReference="19" description="Requested telemetry period, us (the rig rounds to its 2 ms tick, 1-32 ticks)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="64000" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_cpr" valueReference="20" description="Expected counts per revolution (0 = the rig&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="zero_capture" valueReference="21" description="Capture the zero at initialisation (pendulum at rest)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="theta_offset" valueReference="22" description="Offset subtracted from the angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_sign" valueReference="23" description="+1 or -1: sign convention of the plant model" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="V_max" valueReference="24" description="Input clamp" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="esc_mode" valueReference="25" description="Voltage-to-pulse mapping" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="EscMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_min_us" valueReference="26" description="Lowest pulse, us" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_max_us" valueReference="27" description="Highest pulse, us" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_neutral_us" valueReference="28" description="Neutral pulse of 3D ESCs, us" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1500"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_idle_us" valueReference="29" description="Idle (off) pulse of unidirectional ESCs, us" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="deadband_V" valueReference="30" description="|u| below this gives the off pulse" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="theta_limit" valueReference="31" description="Host-side angle trip" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="1.4"/>
    </ScalarVariable>
    <ScalarVariable name="realtime" valueReference="32" description="Pace each step to the wall clock (absolute deadlines)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="realtime_factor" valueReference="33" description="Simulated seconds per wall second" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="max_lateness" valueReference="34" description="Lateness beyond which the motors stop" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="velocity_filter_tau" valueReference="35" description="Low-pass of the rate estimates" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="auto_arm" valueReference="36" description="Arm the motors in the first step, once its size is one the rig keeps" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="arm_delay" valueReference="37" description="ESC arming time after ARMED" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="max_consecutive_bad" valueReference="38" description="Consecutive bad frames before a fault" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="stale_steps" valueReference="39" description="Steps whose telemetry sample was older than three periods (within comm_timeout: outputs hold, the step succeeds)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="lateness" valueReference="40" description="How late the last step&apos;s wall-clock deadline was when its command had gone out" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="stop_frames" valueReference="41" description="STOP frames written to the rig (3 per stop; readable after fmi2Terminate or an error)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="estop_frames" valueReference="42" description="ESTOP frames written to the rig" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="stop_verified" valueReference="43" description="1: telemetry showed the motors disarmed after the last stop; 0: none did within 100 ms; -1: no stop yet" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="5" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="6" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="7" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="8" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="9" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="10" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="11" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="12" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="13" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="14" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="40" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="41" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="42" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="43" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
      <Unknown index="44" dependencies="15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
