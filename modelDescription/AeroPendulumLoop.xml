<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AeroPendulumLoop" guid="{e6db3d8a-7a0b-59d9-9c6e-870413165882}" description="The article&apos;s closed loop in one FMU: scenario signals, LQI / LQ-RVI controller and aero-pendulum stepped in-process in fmu-build run&apos;s Gauss-Seidel order (no delay from theta to u), with the metrics of Table 2 as outputs that hold their final values at the stop time." version="0.1.0" generationTool="vtol-fmi 0.1.0" generationDateAndTime="2026-12-12T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="2">
  <ModelExchange modelIdentifier="AeroPendulumLoop" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="AeroPendulumLoop" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit A="1" s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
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
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="V2">
      <BaseUnit kg="2" m="4" s="-6" A="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="LoopScenario">
      <Enumeration>
        <Item name="A" value="1" description="+60 deg step"/>
        <Item name="B" value="2" description="A with m_p = 0.15 kg added at the arm"/>
        <Item name="C" value="3" description="A with held Gaussian noise on e (golden noise_C)"/>
        <Item name="D" value="4" description="A with +1 V at 20 s and -1 V at 40 s for 0.1 s on u_dist"/>
        <Item name="E" value="5" description="A with the payload torque -m_p g l_p sin(theta_ref) from 30 s"/>
        <Item name="F" value="6" description="+60 deg, then +30 deg more at 30 s"/>
        <Item name="external" value="7" description="theta_ref, u_dist, tau_d and e_noise from the inputs *_ext, sampled at the instants"/>
      </Enumeration>
    </SimpleType>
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
    <SimpleType name="AntiWindup">
      <Enumeration>
        <Item name="clamping" value="1" description="conditional integration: eps holds while u saturates and e pushes it further"/>
        <Item name="back_calculation" value="2" description="eps += (T / t_track) (u - v) / (-k_eps) after the LQI&apos;s increment"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Preset">
      <Enumeration>
        <Item name="calibrated" value="1" description="Kt = 0.20706 in the plant, the gains K_pub / 7.14 (SPEC.md section 2)"/>
        <Item name="table1" value="2" description="Table 1 as printed, the sign-corrected published gains K_pub (60 deg is infeasible)"/>
        <Item name="custom" value="3" description="the parameters Kt and k_th, k_thd, k_thdd, k_eps as given"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="GainSource">
      <Enumeration>
        <Item name="riccati" value="1" description="K from the continuous ARE of (Kt..Lm, Q, R)"/>
        <Item name="explicit" value="2" description="K = [k_th, k_thd, k_thdd, k_eps]"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="GravityModel">
      <Enumeration>
        <Item name="linear" value="1" description="K theta (Eq. 10)"/>
        <Item name="sin" value="2" description="K sin(theta), theta from the hanging vertical"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Integrator">
      <Enumeration>
        <Item name="auto" value="1" description="exact ZOH when linear, RK4 otherwise"/>
        <Item name="zoh" value="2" description="exact zero-order hold (linear model only)"/>
        <Item name="rk4" value="3" description="classical RK4 with bounded substeps"/>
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
    <ScalarVariable name="theta_ref" valueReference="0" description="Reference pitch angle, sampled at the controller&apos;s instants" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="1" description="Arm pitch angle from the hanging vertical" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="thetadot" valueReference="2" description="Arm pitch rate" causality="output" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" derivative="2"/>
    </ScalarVariable>
    <ScalarVariable name="thetaddot" valueReference="3" description="Arm pitch acceleration" causality="output" variability="continuous">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="3"/>
    </ScalarVariable>
    <ScalarVariable name="I" valueReference="4" description="Motor current" causality="output" variability="continuous">
      <Real unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="5" description="Motor voltage, saturated to +-12 V and held between the instants" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="u_dist" valueReference="6" description="Actuator disturbance on the plant (scenario D)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="tau_d" valueReference="7" description="Disturbance torque on the arm (scenario E)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="e_noise" valueReference="8" description="Noise on the tracking error (scenario C)" causality="output" variability="continuous">
      <Real unit="rad" displayUnit="deg"/>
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
    <ScalarVariable name="E_ss" valueReference="17" description="RMS tracking error over the instants so far (Table 2; at the stop time the run&apos;s)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="OS" valueReference="18" description="Overshoot, the largest over the reference steps (NaN: no step)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="t_s" valueReference="19" description="2 % settling time after the steps (NaN: not settled)" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="U_ms" valueReference="20" description="Mean squared control voltage over the instants so far" causality="output" variability="continuous">
      <Real unit="V2"/>
    </ScalarVariable>
    <ScalarVariable name="M_p" valueReference="21" description="Peak deviation after the disturbances (NaN: no disturbance)" causality="output" variability="continuous">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="t_rec" valueReference="22" description="2 % recovery time after the disturbances (NaN: none, or not back)" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ref_ext" valueReference="23" description="Reference used when scenario = external, sampled at the instants" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_dist_ext" valueReference="24" description="Actuator disturbance used when scenario = external" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_d_ext" valueReference="25" description="Disturbance torque used when scenario = external" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="e_noise_ext" valueReference="26" description="Noise on the tracking error used when scenario = external" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="scenario" valueReference="27" description="Which experiment (SPEC.md section 4), or external: the *_ext inputs" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="LoopScenario" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="controller" valueReference="28" description="Control law: lqi, lqrvi or lqi_aw (the LQI with anti-windup, not the article&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="ControllerKind" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="rvi_form" valueReference="29" description="Reading of Eq. 37: recursive (as printed), output modulation or increment" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="RviForm" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="preset" valueReference="30" description="Plant strength with its gains: calibrated, table1, or custom (Kt and k_* as given)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Preset" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="gain_source" valueReference="31" description="Where K comes from: explicit gains (the preset&apos;s) or the Riccati design from Q and R" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GainSource" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="Kt" valueReference="32" description="Plant torque constant under preset = custom" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0" start="0.20706"/>
    </ScalarVariable>
    <ScalarVariable name="k_th" valueReference="33" description="Gain on theta under preset = custom" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" start="1.3403361344537816"/>
    </ScalarVariable>
    <ScalarVariable name="k_thd" valueReference="34" description="Gain on thetadot under preset = custom" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" start="0.4565826330532213"/>
    </ScalarVariable>
    <ScalarVariable name="k_thdd" valueReference="35" description="Gain on thetaddot under preset = custom" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/rad" start="0.1512605042016807"/>
    </ScalarVariable>
    <ScalarVariable name="k_eps" valueReference="36" description="Gain on the error integral under preset = custom" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rad.s)" start="-1.5742296918767509"/>
    </ScalarVariable>
    <ScalarVariable name="q_th" valueReference="37" description="Q weight of theta (riccati)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="65.82"/>
    </ScalarVariable>
    <ScalarVariable name="q_thd" valueReference="38" description="Q weight of thetadot" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="8.66"/>
    </ScalarVariable>
    <ScalarVariable name="q_thdd" valueReference="39" description="Q weight of thetaddot" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="2.15"/>
    </ScalarVariable>
    <ScalarVariable name="q_eps" valueReference="40" description="Q weight of the error integral" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="50.74"/>
    </ScalarVariable>
    <ScalarVariable name="R" valueReference="41" description="Input weight R (&gt; 0, riccati)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="1.14"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="42" description="Sample period: the controller&apos;s instants, at which the loop samples" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="J" valueReference="43" description="Arm inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" start="0.058"/>
    </ScalarVariable>
    <ScalarVariable name="B" valueReference="44" description="Viscous friction" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" start="0.041"/>
    </ScalarVariable>
    <ScalarVariable name="K" valueReference="45" description="Restoring stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" min="0" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="Rm" valueReference="46" description="Armature resistance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="Lm" valueReference="47" description="Armature inductance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" min="0" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="theta_0" valueReference="48" description="Initial arm angle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="omega_0" valueReference="49" description="Initial arm rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I_0" valueReference="50" description="Initial motor current" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity" valueReference="51" description="Gravity model: linear K theta or K sin(theta)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GravityModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_c" valueReference="52" description="Coulomb friction (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_s" valueReference="53" description="Stiction breakaway (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_db" valueReference="54" description="Motor dead zone half-width (0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="integrator" valueReference="55" description="How the plant is stepped" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Integrator" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="rk4_max_substep" valueReference="56" description="Longest RK4 substep" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="step" valueReference="57" description="First reference step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="step2" valueReference="58" description="Second step of F" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.5235987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="t_step2" valueReference="59" description="Time of F&apos;s second step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="pulse" valueReference="60" description="Amplitude of D&apos;s pulses" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="pulse_width" valueReference="61" description="Width of D&apos;s pulses" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="t_pulse1" valueReference="62" description="Start of D&apos;s +pulse" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="t_pulse2" valueReference="63" description="Start of D&apos;s -pulse" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="m_p" valueReference="64" description="Mass added at the arm in B, payload of E" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="l_p" valueReference="65" description="Lever arm of B&apos;s mass and E&apos;s payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="t_payload" valueReference="66" description="Start of E&apos;s payload torque" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="prefilter_tau" valueReference="67" description="Reference prefilter time constant (0 = raw steps)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gain_th" valueReference="68" description="Gain on theta in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_thd" valueReference="69" description="Gain on thetadot in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_thdd" valueReference="70" description="Gain on thetaddot in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V.s2/rad"/>
    </ScalarVariable>
    <ScalarVariable name="gain_eps" valueReference="71" description="Gain on the error integral in use" causality="calculatedParameter" variability="fixed">
      <Real unit="V/(rad.s)"/>
    </ScalarVariable>
    <ScalarVariable name="der(I)" valueReference="72" description="Rate of change of the motor current (Model Exchange&apos;s third state derivative)" causality="local" variability="continuous">
      <Real unit="A/s" derivative="5"/>
    </ScalarVariable>
    <ScalarVariable name="anti_windup" valueReference="73" description="Anti-windup of controller = lqi_aw: clamping (conditional integration) or back_calculation" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="AntiWindup" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="t_track" valueReference="74" description="Tracking time of the back-calculation anti-windup" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="0.1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="3" dependencies="3"/>
      <Unknown index="4" dependencies="2 3 5"/>
      <Unknown index="5" dependencies="5"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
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
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="3"/>
      <Unknown index="4" dependencies="2 3 5"/>
      <Unknown index="73" dependencies="5"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="2" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="3" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="4" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="5" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="6" dependencies="24 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="7" dependencies="25 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="8" dependencies="26 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="9" dependencies="27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="10" dependencies="24 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="11" dependencies="24 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="12" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="13" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="14" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="15" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="16" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="17" dependencies="24 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="18" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="19" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="20" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="21" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="22" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="23" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="69" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="70" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="71" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="72" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
      <Unknown index="73" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 74 75"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
