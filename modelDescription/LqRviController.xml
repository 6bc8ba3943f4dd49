<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LqRviController" guid="{09b91439-2098-5080-928f-527abeb5ee21}" description="LQI and LQ-RVI pitch trackers of the VTOL aero-pendulum article (Eq. 18-37), and an LQI with anti-windup as their rival (not the article&apos;s), sampled at T with a zero-order-held, saturated output. Gains from the continuous Riccati equation of the augmented model or given explicitly." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="LqRviController" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="LqRviController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="ControllerKind">
      <Enumeration>
        <Item name="lqi" value="1" description="linear quadratic integral tracker (Eq. 26)"/>
        <Item name="lqrvi" value="2" description="LQI with the rate-varying integral (Eq. 27-37)"/>
        <Item name="lqi_aw" value="3" description="LQI with anti-windup, clamping or back-calculation (SPEC.md section 3, not the article&apos;s)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="RviForm">
      <Enumeration>
        <Item name="recursive" value="1" description="Eq. 37 as printed: eps = (eps + (e + Ka brk) T) m"/>
        <Item name="output_modulation" value="2" description="unmodulated integrator z, eps = z m enters u"/>
        <Item name="increment" value="3" description="the rate is modulated: eps = eps + m (e + Ka brk) T"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="GainSource">
      <Enumeration>
        <Item name="riccati" value="1" description="K from the continuous ARE of (Kt..Lm, Q, R)"/>
        <Item name="explicit" value="2" description="K = [k_th, k_thd, k_thdd, k_eps]"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="AntiWindup">
      <Enumeration>
        <Item name="clamping" value="1" description="conditional integration: eps holds while u saturates and e pushes it further"/>
        <Item name="back_calculation" value="2" description="eps += (T / t_track) (u - v) / (-k_eps) after the LQI&apos;s increment"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="MeasuredDerivative">
      <Enumeration>
        <Item name="inputs" value="1" description="thetadot and thetaddot inputs"/>
        <Item name="backward" value="2" description="backward differences of theta"/>
        <Item name="dirty" value="3" description="dirty derivative s/(tau s + 1) of theta, twice"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ReferenceDerivative">
      <Enumeration>
        <Item name="backward" value="1" description="backward differences of theta_ref, r[-1] = 0"/>
        <Item name="dirty" value="2" description="dirty derivative with tau_r, twice"/>
        <Item name="inputs" value="3" description="theta_ref_dot and theta_ref_ddot inputs"/>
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
    <ScalarVariable name="theta_ref" valueReference="0" description="Reference pitch angle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="1" description="Measured pitch angle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="thetadot" valueReference="2" description="Measured pitch rate (used when derivative_source = inputs)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="thetaddot" valueReference="3" description="Measured pitch acceleration (used when derivative_source = inputs)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_noise" valueReference="4" description="Noise added to the tracking error (scenario C)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref_dot" valueReference="5" description="Reference rate (used when reference_derivative = inputs)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref_ddot" valueReference="6" description="Reference acceleration (used when reference_derivative = inputs)" causality="input" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="7" description="Motor voltage, saturated to +-u_max and held between samples" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u_raw" valueReference="8" description="Motor voltage before saturation" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="e" valueReference="9" description="Tracking error e = theta_ref - theta + e_noise" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="eps" valueReference="10" description="Error integral that enters u" causality="output" variability="continuous">
      <Real unit="rad.s" displayUnit="deg.s"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="11" description="Integral modulator m = sech(alpha edot^2) (1 for LQI)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="12" description="Modulator gain alpha (Eq. 29)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="delta" valueReference="13" description="Braking variance delta (Eq. 35)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="brk" valueReference="14" description="Braking acceleration (Eq. 34; 0 for LQI)" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="thref_dot" valueReference="15" description="Reference rate in use" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="thref_ddot" valueReference="16" description="Reference acceleration in use" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2"/>
    </ScalarVariable>
    <ScalarVariable name="controller" valueReference="17" description="Control law: lqi, lqrvi or lqi_aw (the LQI with anti-windup, not the article&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ControllerKind" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="rvi_form" valueReference="18" description="Reading of Eq. 37: recursive (as printed), output modulation or increment" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="RviForm" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="gain_source" valueReference="19" description="Where K comes from: riccati design or explicit gains" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GainSource" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_th" valueReference="20" description="Q weight of theta (Riccati design)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="65.82"/>
    </ScalarVariable>
    <ScalarVariable name="q_thd" valueReference="21" description="Q weight of thetadot" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="8.66"/>
    </ScalarVariable>
    <ScalarVariable name="q_thdd" valueReference="22" description="Q weight of thetaddot" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="2.15"/>
    </ScalarVariable>
    <ScalarVariable name="q_eps" valueReference="23" description="Q weight of the error integral" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="50.74"/>
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="24" description="Input weight R (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1.14"/>
    </ScalarVariable>
    <ScalarVariable name="Kt" valueReference="25" description="Design model torque constant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0" start="0.029"/>
    </ScalarVariable>
    <ScalarVariable name="J" valueReference="26" description="Design model inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.058"/>
    </ScalarVariable>
    <ScalarVariable name="B" valueReference="27" description="Design model viscous friction" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.041"/>
    </ScalarVariable>
    <ScalarVariable name="K" valueReference="28" description="Design model stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="Rm" valueReference="29" description="Design model resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="Lm" valueReference="30" description="Design model inductance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="k_th" valueReference="31" description="Explicit gain on theta (gain_source = explicit)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" start="9.57"/>
    </ScalarVariable>
    <ScalarVariable name="k_thd" valueReference="32" description="Explicit gain on thetadot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" start="3.26"/>
    </ScalarVariable>
    <ScalarVariable name="k_thdd" valueReference="33" description="Explicit gain on thetaddot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/rad" start="1.08"/>
    </ScalarVariable>
    <ScalarVariable name="k_eps" valueReference="34" description="Explicit gain on the error integral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rad.s)" start="-11.24"/>
    </ScalarVariable>
    <ScalarVariable name="Ka" valueReference="35" description="Braking-acceleration gain (Eq. 37)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s2" start="8.18"/>
    </ScalarVariable>
    <ScalarVariable name="alpha_max" valueReference="36" description="Modulator scale (Eq. 29)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="36.8"/>
    </ScalarVariable>
    <ScalarVariable name="delta_max" valueReference="37" description="Braking variance scale (Eq. 35)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="25.6"/>
    </ScalarVariable>
    <ScalarVariable name="thd_max" valueReference="38" description="Reference-rate scale of alpha (not in the article)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="thdd_max" valueReference="39" description="Reference-acceleration scale of delta (not in the article)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s2" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="40" description="Sample period" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="u_max" valueReference="41" description="Output saturation |u| &lt;= u_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="derivative_source" valueReference="42" description="Where thetadot and thetaddot come from" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="MeasuredDerivative" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="43" description="Time constant of the dirty measured derivative" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="reference_derivative" valueReference="44" description="Where the reference derivatives come from" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ReferenceDerivative" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_r" valueReference="45" description="Time constant of the dirty reference derivative" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="encoder_cpr" valueReference="46" description="Encoder quantisation of theta in counts per revolution (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_th" valueReference="47" description="Gain on theta in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_thd" valueReference="48" description="Gain on thetadot in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_thdd" valueReference="49" description="Gain on thetaddot in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V.s2/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_eps" valueReference="50" description="Gain on the error integral in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V/(rad.s)"/>
    </ScalarVariable>
    <ScalarVariable name="riccati_residual" valueReference="51" description="Relative residual of the Riccati solution (0 for explicit gains)" causality="calculatedParameter" variability="fixed">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="sensor_delay" valueReference="52" description="Sensor delay in samples: the law sees theta (and the measured derivative inputs) of this many ticks before" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="10" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="anti_windup" valueReference="53" description="Anti-windup of controller = lqi_aw: clamping (conditional integration) or back_calculation" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="AntiWindup" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_track" valueReference="54" description="Tracking time of the back-calculation anti-windup" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="10" dependencies="1 2 5 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="12" dependencies="1 2 3 6 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="13" dependencies="1 6 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="14" dependencies="1 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="15" dependencies="6 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="16" dependencies="1 6 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="17" dependencies="1 7 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="48" dependencies="18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="49" dependencies="18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="50" dependencies="18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="51" dependencies="18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
      <Unknown index="52" dependencies="18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 53 54 55"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
