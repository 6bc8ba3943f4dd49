<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="LqRviController" instantiationToken="{02ecb93d-bb33-5a70-aaff-64d36b738a5e}" description="LQI and LQ-RVI pitch trackers of the VTOL aero-pendulum article (Eq. 18-37), and an LQI with anti-windup as their rival (not the article&apos;s), sampled at T with a zero-order-held, saturated output. Gains from the continuous Riccati equation of the augmented model or given explicitly." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="LqRviController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="LqRviController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="rad.s">
      <BaseUnit s="1" rad="1"/>
      <DisplayUnit name="deg.s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s2/rad">
      <BaseUnit kg="1" m="2" s="-1" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V/(rad.s)">
      <BaseUnit kg="1" m="2" s="-4" A="-1" rad="-1"/>
    </Unit>
    <Unit name="s2">
      <BaseUnit s="2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="rad in deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s in deg/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="rad/s2 in deg/s2" unit="rad/s2" displayUnit="deg/s2"/>
    <Float64Type name="V" unit="V"/>
    <Float64Type name="rad.s in deg.s" unit="rad.s" displayUnit="deg.s"/>
    <Float64Type name="N.m/A" unit="N.m/A"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="N.m.s/rad" unit="N.m.s/rad"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
    <Float64Type name="Ohm" unit="Ohm"/>
    <Float64Type name="H" unit="H"/>
    <Float64Type name="V/rad" unit="V/rad"/>
    <Float64Type name="V.s/rad" unit="V.s/rad"/>
    <Float64Type name="V.s2/rad" unit="V.s2/rad"/>
    <Float64Type name="V/(rad.s)" unit="V/(rad.s)"/>
    <Float64Type name="s2" unit="s2"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="s" unit="s"/>
    <EnumerationType name="ControllerKind">
      <Item name="lqi" value="1" description="linear quadratic integral tracker (Eq. 26)"/>
      <Item name="lqrvi" value="2" description="LQI with the rate-varying integral (Eq. 27-37)"/>
      <Item name="lqi_aw" value="3" description="LQI with anti-windup, clamping or back-calculation (SPEC.md section 3, not the article&apos;s)"/>
    </EnumerationType>
    <EnumerationType name="RviForm">
      <Item name="recursive" value="1" description="Eq. 37 as printed: eps = (eps + (e + Ka brk) T) m"/>
      <Item name="output_modulation" value="2" description="unmodulated integrator z, eps = z m enters u"/>
      <Item name="increment" value="3" description="the rate is modulated: eps = eps + m (e + Ka brk) T"/>
    </EnumerationType>
    <EnumerationType name="GainSource">
      <Item name="riccati" value="1" description="K from the continuous ARE of (Kt..Lm, Q, R)"/>
      <Item name="explicit" value="2" description="K = [k_th, k_thd, k_thdd, k_eps]"/>
    </EnumerationType>
    <EnumerationType name="AntiWindup">
      <Item name="clamping" value="1" description="conditional integration: eps holds while u saturates and e pushes it further"/>
      <Item name="back_calculation" value="2" description="eps += (T / t_track) (u - v) / (-k_eps) after the LQI&apos;s increment"/>
    </EnumerationType>
    <EnumerationType name="MeasuredDerivative">
      <Item name="inputs" value="1" description="thetadot and thetaddot inputs"/>
      <Item name="backward" value="2" description="backward differences of theta"/>
      <Item name="dirty" value="3" description="dirty derivative s/(tau s + 1) of theta, twice"/>
    </EnumerationType>
    <EnumerationType name="ReferenceDerivative">
      <Item name="backward" value="1" description="backward differences of theta_ref, r[-1] = 0"/>
      <Item name="dirty" value="2" description="dirty derivative with tau_r, twice"/>
      <Item name="inputs" value="3" description="theta_ref_dot and theta_ref_ddot inputs"/>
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
    <Float64 name="time" valueReference="55" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Reference pitch angle" causality="input" variability="continuous" declaredType="rad in deg" start="0"/>
    <Float64 name="theta" valueReference="1" description="Measured pitch angle" causality="input" variability="continuous" declaredType="rad in deg" start="0"/>
    <Float64 name="thetadot" valueReference="2" description="Measured pitch rate (used when derivative_source = inputs)" causality="input" variability="continuous" declaredType="rad/s in deg/s" start="0"/>
    <Float64 name="thetaddot" valueReference="3" description="Measured pitch acceleration (used when derivative_source = inputs)" causality="input" variability="continuous" declaredType="rad/s2 in deg/s2" start="0"/>
    <Float64 name="e_noise" valueReference="4" description="Noise added to the tracking error (scenario C)" causality="input" variability="continuous" declaredType="rad in deg" start="0"/>
    <Float64 name="theta_ref_dot" valueReference="5" description="Reference rate (used when reference_derivative = inputs)" causality="input" variability="continuous" declaredType="rad/s in deg/s" start="0"/>
    <Float64 name="theta_ref_ddot" valueReference="6" description="Reference acceleration (used when reference_derivative = inputs)" causality="input" variability="continuous" declaredType="rad/s2 in deg/s2" start="0"/>
    <Float64 name="u" valueReference="7" description="Motor voltage, saturated to +-u_max and held between samples" causality="output" variability="continuous" declaredType="V"/>
    <Float64 name="u_raw" valueReference="8" description="Motor voltage before saturation" causality="output" variability="continuous" declaredType="V"/>
    <Float64 name="e" valueReference="9" description="Tracking error e = theta_ref - theta + e_noise" causality="output" variability="continuous" declaredType="rad in deg"/>
    <Float64 name="eps" valueReference="10" description="Error integral that enters u" causality="output" variability="continuous" declaredType="rad.s in deg.s"/>
    <Float64 name="m" valueReference="11" description="Integral modulator m = sech(alpha edot^2) (1 for LQI)" causality="output" variability="continuous"/>
    <Float64 name="alpha" valueReference="12" description="Modulator gain alpha (Eq. 29)" causality="output" variability="continuous"/>
    <Float64 name="delta" valueReference="13" description="Braking variance delta (Eq. 35)" causality="output" variability="continuous"/>
    <Float64 name="brk" valueReference="14" description="Braking acceleration (Eq. 34; 0 for LQI)" causality="output" variability="continuous" declaredType="rad/s2 in deg/s2"/>
    <Float64 name="thref_dot" valueReference="15" description="Reference rate in use" causality="output" variability="continuous" declaredType="rad/s in deg/s"/>
    <Float64 name="thref_ddot" valueReference="16" description="Reference acceleration in use" causality="output" variability="continuous" declaredType="rad/s2 in deg/s2"/>
    <Enumeration name="controller" valueReference="17" description="Control law: lqi, lqrvi or lqi_aw (the LQI with anti-windup, not the article&apos;s)" causality="parameter" variability="fixed" initial="exact" declaredType="ControllerKind" start="2"/>
    <Enumeration name="rvi_form" valueReference="18" description="Reading of Eq. 37: recursive (as printed), output modulation or increment" causality="parameter" variability="fixed" initial="exact" declaredType="RviForm" start="1"/>
    <Enumeration name="gain_source" valueReference="19" description="Where K comes from: riccati design or explicit gains" causality="parameter" variability="fixed" initial="exact" declaredType="GainSource" start="1"/>
    <Float64 name="q_th" valueReference="20" description="Q weight of theta (Riccati design)" causality="parameter" variability="fixed" initial="exact" min="0" start="65.82"/>
    <Float64 name="q_thd" valueReference="21" description="Q weight of thetadot" causality="parameter" variability="fixed" initial="exact" min="0" start="8.66"/>
    <Float64 name="q_thdd" valueReference="22" description="Q weight of thetaddot" causality="parameter" variability="fixed" initial="exact" min="0" start="2.15"/>
    <Float64 name="q_eps" valueReference="23" description="Q weight of the error integral" causality="parameter" variability="fixed" initial="exact" min="0" start="50.74"/>
    <Float64 name="R" valueReference="24" description="Input weight R (&gt; 0)" causality="parameter" variability="fixed" initial="exact" min="0" start="1.14"/>
    <Float64 name="Kt" valueReference="25" description="Design model torque constant" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/A" min="0" start="0.029"/>
    <Float64 name="J" valueReference="26" description="Design model inertia" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" min="0" start="0.058"/>
    <Float64 name="B" valueReference="27" description="Design model viscous friction" causality="parameter" variability="fixed" initial="exact" declaredType="N.m.s/rad" min="0" start="0.041"/>
    <Float64 name="K" valueReference="28" description="Design model stiffness" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" min="0" start="0.32"/>
    <Float64 name="Rm" valueReference="29" description="Design model resistance" causality="parameter" variability="fixed" initial="exact" declaredType="Ohm" min="0" start="3"/>
    <Float64 name="Lm" valueReference="30" description="Design model inductance" causality="parameter" variability="fixed" initial="exact" declaredType="H" min="0" start="0.06"/>
    <Float64 name="k_th" valueReference="31" description="Explicit gain on theta (gain_source = explicit)" causality="parameter" variability="fixed" initial="exact" declaredType="V/rad" start="9.57"/>
    <Float64 name="k_thd" valueReference="32" description="Explicit gain on thetadot" causality="parameter" variability="fixed" initial="exact" declaredType="V.s/rad" start="3.26"/>
    <Float64 name="k_thdd" valueReference="33" description="Explicit gain on thetaddot" causality="parameter" variability="fixed" initial="exact" declaredType="V.s2/rad" start="1.08"/>
    <Float64 name="k_eps" valueReference="34" description="Explicit gain on the error integral" causality="parameter" variability="fixed" initial="exact" declaredType="V/(rad.s)" start="-11.24"/>
    <Float64 name="Ka" valueReference="35" description="Braking-acceleration gain (Eq. 37)" causality="parameter" variability="fixed" initial="exact" declaredType="s2" start="8.18"/>
    <Float64 name="alpha_max" valueReference="36" description="Modulator scale (Eq. 29)" causality="parameter" variability="fixed" initial="exact" min="0" start="36.8"/>
    <Float64 name="delta_max" valueReference="37" description="Braking variance scale (Eq. 35)" causality="parameter" variability="fixed" initial="exact" min="0" start="25.6"/>
    <Float64 name="thd_max" valueReference="38" description="Reference-rate scale of alpha (not in the article)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="0" start="1"/>
    <Float64 name="thdd_max" valueReference="39" description="Reference-acceleration scale of delta (not in the article)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s2" min="0" start="10"/>
    <Float64 name="T" valueReference="40" description="Sample period" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.002"/>
    <Float64 name="u_max" valueReference="41" description="Output saturation |u| &lt;= u_max" causality="parameter" variability="fixed" initial="exact" declaredType="V" min="0" start="12"/>
    <Enumeration name="derivative_source" valueReference="42" description="Where thetadot and thetaddot come from" causality="parameter" variability="fixed" initial="exact" declaredType="MeasuredDerivative" start="1"/>
    <Float64 name="tau" valueReference="43" description="Time constant of the dirty measured derivative" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.02"/>
    <Enumeration name="reference_derivative" valueReference="44" description="Where the reference derivatives come from" causality="parameter" variability="fixed" initial="exact" declaredType="ReferenceDerivative" start="1"/>
    <Float64 name="tau_r" valueReference="45" description="Time constant of the dirty reference derivative" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.02"/>
    <Int32 name="encoder_cpr" valueReference="46" description="Encoder quantisation of theta in counts per revolution (0 = off)" causality="parameter" variability="fixed" initial="exact" min="0" start="0"/>
    <Float64 name="gain_th" valueReference="47" description="Gain on theta in use" causality="calculatedParameter" variability="fixed" declaredType="V/rad"/>
    <Float64 name="gain_thd" valueReference="48" description="Gain on thetadot in use" causality="calculatedParameter" variability="fixed" declaredType="V.s/rad"/>
    <Float64 name="gain_thdd" valueReference="49" description="Gain on thetaddot in use" causality="calculatedParameter" variability="fixed" declaredType="V.s2/rad"/>
    <Float64 name="gain_eps" valueReference="50" description="Gain on the error integral in use" causality="calculatedParameter" variability="fixed" declaredType="V/(rad.s)"/>
    <Float64 name="riccati_residual" valueReference="51" description="Relative residual of the Riccati solution (0 for explicit gains)" causality="calculatedParameter" variability="fixed"/>
    <Int32 name="sensor_delay" valueReference="52" description="Sensor delay in samples: the law sees theta (and the measured derivative inputs) of this many ticks before" causality="parameter" variability="fixed" initial="exact" min="0" max="10" start="0"/>
    <Enumeration name="anti_windup" valueReference="53" description="Anti-windup of controller = lqi_aw: clamping (conditional integration) or back_calculation" causality="parameter" variability="fixed" initial="exact" declaredType="AntiWindup" start="1"/>
    <Float64 name="t_track" valueReference="54" description="Tracking time of the back-calculation anti-windup" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0" start="0.1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies="0 1 2 3 4 5 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="8" dependencies="0 1 2 3 4 5 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="9" dependencies="0 1 4 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="10" dependencies="0 1 2 3 4 5 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="11" dependencies="0 1 2 5 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="12" dependencies="0 5 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="13" dependencies="0 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="14" dependencies="5 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="15" dependencies="0 5 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="16" dependencies="0 6 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="47" dependencies="17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="48" dependencies="17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="49" dependencies="17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="50" dependencies="17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
    <InitialUnknown valueReference="51" dependencies="17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 52 53 54"/>
  </ModelStructure>
</fmiModelDescription>
